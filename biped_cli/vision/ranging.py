"""Monocular ranging: where the ball is from the camera model and the detection alone.

A robot with one camera knows its intrinsics, an estimate of its own pose and the ball's true
radius R. Two cues then give the range along the viewing ray through the pixel of the
sphere's centre:

* **size**: the outline of a sphere is an ellipse whose across (minor) semi-axis is
  b = f R / sqrt(Z^2 - R^2), Z the centre's depth along the optical axis. With the centre at
  angle t off the axis (Z = D cos t) that gives the range D = R sqrt(f^2 + b^2) / (b cos t).
  It needs no pose, only the radius in pixels, so its error is the radius's relative error.
* **ground**: a ball resting on flat ground has its centre on the plane z = R; the ray meets
  that plane at D = H / sin(delta), H the camera's height above the plane and delta the
  ray's depression angle, both from the estimated pose. Its error grows as D / tan(delta)
  times the angle's error: good near, poor far.

Each cue carries a standard deviation from a small error model (``VisionConfig.ranging_*``);
the answer is their inverse-variance mean. Cues that disagree by more than
``ranging_max_disagreement`` standard deviations mean one of them is wrong (a mis-sized
detection, a ball off the ground, a poor pose estimate): the cue with the smaller standard
deviation is kept alone rather than averaging the error in. ``ranging: depth`` reads the
renderer's depth buffer instead: a noise-free depth sensor that a monocular robot does not
have, kept as an idealised reference.

Everything is a function of the camera (view and projection matrices, image size) and the
detection (centre and radius in pixels), never of the robot that carries the camera.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.vision.localization import (
    localize_from_depth,
    localize_on_plane,
    pixel_ray,
    sphere_centre_pixel,
)

CAMERA_MODEL = "camera model"
DEPTH_BUFFER = "depth buffer"


@dataclass(frozen=True)
class BallRange:
    """Where the ball's centre is (world m) and how it was found."""

    world_xyz_m: tuple[float, float, float]
    range_m: float  # camera centre -> ball centre
    sigma_m: float | None  # the error model's standard deviation (None for the depth buffer)
    method: str  # CAMERA_MODEL or DEPTH_BUFFER
    cue: str  # "size+ground", "size", "ground", "... (cues disagree)" or "depth"
    size_range_m: float | None = None
    ground_range_m: float | None = None
    size_sigma_m: float | None = None
    ground_sigma_m: float | None = None

    def as_dict(self) -> dict:
        """The fields as plain JSON-ready values."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}


def camera_centre(view: np.ndarray) -> np.ndarray:
    """World position of the camera centre from its 4x4 view matrix."""
    return np.linalg.inv(view)[:3, 3]


def _optical_axis(view: np.ndarray) -> np.ndarray:
    """World direction the camera looks along (OpenGL cameras look down their -z)."""
    return -np.linalg.inv(view)[:3, 2]


def size_cue(radius_px: float, ray_dir: np.ndarray, view: np.ndarray, focal_px: float,
             cfg: VisionConfig) -> tuple[float, float]:
    """Range (m) from the outline's across-radius, and its standard deviation (m)."""
    cos_t = float(np.clip(np.dot(ray_dir, _optical_axis(view)), 1e-3, 1.0))
    b = max(float(radius_px), 1e-3)
    d = cfg.ball_radius_m * math.hypot(focal_px, b) / (b * cos_t)
    rel = math.hypot(cfg.ranging_radius_sigma, cfg.ranging_pixel_sigma_px / b)
    return d, d * rel


def ground_cue(u: float, v: float, radius_px: float, view, proj, width: int, height: int,
               cfg: VisionConfig) -> tuple[float, float] | None:
    """Range (m) where the ray meets the plane z = ball radius, and its standard deviation;
    None when the ray does not go down steeply enough to meet it in front of the camera."""
    eye = camera_centre(view)
    h = float(eye[2]) - cfg.ball_radius_m
    o, d = pixel_ray(u, v, view, proj, width, height)
    sin_dep = -float(d[2])
    if h <= 0 or sin_dep < math.sin(math.radians(1.0)):
        return None
    p = localize_on_plane(u, v, view, proj, width, height, cfg.ball_radius_m)
    if p is None:
        return None
    rng = float(np.linalg.norm(p - eye))
    focal = 0.5 * height * proj[1, 1]
    centre_px = max(cfg.ranging_pixel_sigma_px, 0.03 * radius_px)  # the centre's pixel error
    ang = math.hypot(math.radians(cfg.ranging_pitch_sigma_deg), centre_px / focal)
    tan_dep = sin_dep / math.sqrt(max(1.0 - sin_dep ** 2, 1e-12))
    sigma = math.hypot(rng / tan_dep * ang, cfg.ranging_height_sigma_m / sin_dep)
    return rng, sigma


def range_ball(centre_px, radius_px: float, view: np.ndarray, proj: np.ndarray, width: int,
               height: int, cfg: VisionConfig, depth: np.ndarray | None = None) -> BallRange | None:
    """The ball's centre from a detection's outline centre and across-radius (px), with the
    configured ranging (``cfg.ranging``); None when no cue applies.

    ``depth`` (the renderer's depth buffer) is needed for, and only used by, ``ranging:
    depth``.
    """
    u, v = sphere_centre_pixel(*centre_px, radius_px, proj, width, height)
    eye = camera_centre(view)
    if cfg.ranging == "depth":
        if depth is None:
            raise ConfigError("vision.ranging depth needs the renderer's depth buffer; a photo "
                              "has none (use vision.ranging camera)")
        p = localize_from_depth(u, v, depth, view, proj, cfg.ball_radius_m)
        return BallRange(tuple(float(c) for c in p), float(np.linalg.norm(p - eye)), None,
                         DEPTH_BUFFER, "depth")
    _, ray = pixel_ray(u, v, view, proj, width, height)
    focal = 0.5 * height * proj[1, 1]
    size = size_cue(radius_px, ray, view, focal, cfg) if cfg.ranging_cues != "ground" else None
    ground = ground_cue(u, v, radius_px, view, proj, width, height, cfg) \
        if cfg.ranging_cues != "size" else None
    rng, sigma, cue = _fuse(size, ground, cfg)
    if rng is None:
        return None
    p = eye + rng * ray
    return BallRange(tuple(float(c) for c in p), rng, sigma, CAMERA_MODEL, cue,
                     None if size is None else size[0], None if ground is None else ground[0],
                     None if size is None else size[1], None if ground is None else ground[1])


def _fuse(size, ground, cfg: VisionConfig):
    """(range, sigma, cue name) from the available cues, or (None, None, '')."""
    if size is None and ground is None:
        return None, None, ""
    if ground is None:
        return size[0], size[1], "size"
    if size is None:
        return ground[0], ground[1], "ground"
    (ds, ss), (dg, sg) = size, ground
    if abs(ds - dg) > cfg.ranging_max_disagreement * math.hypot(ss, sg):
        # one of them is wrong (a mis-sized detection, a ball off the ground, a bad pose):
        # averaging would spread the error, so the one the error model trusts more is kept
        return (ds, ss, "size (cues disagree)") if ss < sg else (dg, sg, "ground (cues disagree)")
    ws, wg = 1.0 / ss ** 2, 1.0 / sg ** 2
    return (ws * ds + wg * dg) / (ws + wg), 1.0 / math.sqrt(ws + wg), "size+ground"
