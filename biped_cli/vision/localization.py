"""Pixels to world points and back (thesis 4.6, 5.3: localization of the identified object).

Matrices are 4x4 OpenGL-style view and projection matrices acting on column vectors, as
``scene.camera_matrices`` returns them. Pixel coordinates follow PyBullet's TinyRenderer, as
measured on rendered balls: pixel column i, row j samples the image plane at window point
(i, H - 1 - j), i.e. u = (x_ndc + 1) W / 2 and v = H - 1 - (y_ndc + 1) H / 2.
"""

from __future__ import annotations

import math

import numpy as np


def project(world_xyz, view: np.ndarray, proj: np.ndarray, width: int, height: int):
    """Pixel (u, v) of a world point, or None if it is behind the camera."""
    clip = proj @ view @ np.append(np.asarray(world_xyz, float), 1.0)
    if clip[3] <= 0:
        return None
    ndc = clip[:3] / clip[3]
    return (ndc[0] + 1.0) * 0.5 * width, height - 1.0 - (ndc[1] + 1.0) * 0.5 * height


def _ndc(u: float, v: float, width: int, height: int) -> tuple[float, float]:
    """Normalized device x, y of pixel (u, v) (the inverse of project's last step)."""
    return 2.0 * u / width - 1.0, 2.0 * (height - 1.0 - v) / height - 1.0


def principal_point(width: int, height: int) -> tuple[float, float]:
    """Pixel where the optical axis meets the image."""
    return width / 2.0, height / 2.0 - 1.0


def pixel_ray(u: float, v: float, view: np.ndarray, proj: np.ndarray, width: int,
              height: int) -> tuple[np.ndarray, np.ndarray]:
    """Origin and unit direction (world) of the viewing ray through pixel (u, v)."""
    inv = np.linalg.inv(proj @ view)
    x, y = _ndc(u, v, width, height)
    pts = []
    for z in (-1.0, 1.0):
        w = inv @ np.array([x, y, z, 1.0])
        pts.append(w[:3] / w[3])
    d = pts[1] - pts[0]
    return pts[0], d / np.linalg.norm(d)


def localize_on_plane(u: float, v: float, view: np.ndarray, proj: np.ndarray, width: int,
                      height: int, plane_z_m: float = 0.0) -> np.ndarray | None:
    """World point where pixel (u, v)'s ray meets the plane z = plane_z_m (None: never)."""
    o, d = pixel_ray(u, v, view, proj, width, height)
    if abs(d[2]) < 1e-9:
        return None
    t = (plane_z_m - o[2]) / d[2]
    return o + t * d if t > 0 else None


def localize_from_depth(u: float, v: float, depth: np.ndarray, view: np.ndarray,
                        proj: np.ndarray, beyond_m: float = 0.0) -> np.ndarray:
    """World point seen at pixel (u, v) from the depth buffer, moved beyond_m further along
    the ray (pass the ball radius to go from its visible surface to its centre)."""
    h, w = depth.shape
    iu, iv = int(np.clip(round(u), 0, w - 1)), int(np.clip(round(v), 0, h - 1))
    x, y = _ndc(u, v, w, h)
    p = np.linalg.inv(proj @ view) @ np.array([x, y, 2.0 * float(depth[iv, iu]) - 1.0, 1.0])
    point = p[:3] / p[3]
    o, d = pixel_ray(u, v, view, proj, w, h)
    return point + beyond_m * d


def sphere_centre_pixel(u: float, v: float, radius_px: float, proj: np.ndarray, width: int,
                        height: int) -> tuple[float, float]:
    """Pixel of a sphere's centre from its outline's centre (u, v) and across-radius.

    Off the optical axis a sphere images as an ellipse whose centre lies farther out than
    the centre's own projection: at angle t off axis with angular radius a, the outline spans
    tan(t - a) .. tan(t + a). Solved here for t with a few Newton steps.
    """
    f = 0.5 * height * proj[1, 1]  # focal length in pixels (square pixels)
    cx, cy = principal_point(width, height)
    rho = math.hypot(u - cx, v - cy)
    if rho < 1e-9:
        return u, v
    t = math.atan(rho / f)
    a = math.atan(radius_px * math.cos(t) / f)
    for _ in range(4):
        g = 0.5 * (math.tan(t + a) + math.tan(t - a)) - rho / f
        dg = 0.5 * (1 / math.cos(t + a) ** 2 + 1 / math.cos(t - a) ** 2)
        t -= g / dg
    k = f * math.tan(t) / rho
    return cx + (u - cx) * k, cy + (v - cy) * k


def localize_ball(centre_px, radius_px: float, view: np.ndarray, proj: np.ndarray, width: int,
                  height: int, ball_radius_m: float, depth: np.ndarray | None = None):
    """World centre of a ball seen with outline centre centre_px: through the depth buffer
    when given, else on the plane z = ball_radius_m (None when the ray never gets there)."""
    u, v = sphere_centre_pixel(*centre_px, radius_px, proj, width, height)
    if depth is not None:
        return localize_from_depth(u, v, depth, view, proj, ball_radius_m)
    return localize_on_plane(u, v, view, proj, width, height, ball_radius_m)


def distance_from_robot(world_xy, robot_xy=(0.0, 0.0)) -> float:
    """Ground distance (m) between the robot origin and a world point (thesis 4.6, 5.3)."""
    return float(math.hypot(world_xy[0] - robot_xy[0], world_xy[1] - robot_xy[1]))
