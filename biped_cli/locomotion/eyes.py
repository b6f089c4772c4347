"""Watching the ball while walking (thesis 8.1 steps 1-2 and 8.3): the torso camera's live
view, the detection pipeline, and where the robot believes its camera is.

At every touchdown the torso camera's frame is rendered from where the camera really is (the
scene's ball and ground, as ``sim.scene`` draws them for ``biped detect``) and searched for
the ball. A found ball is localized by the configured ranging (``vision.ranging``: ``camera``,
the camera model alone, or ``depth``, the renderer's idealised depth buffer;
``biped_cli.vision.ranging``), with the robot's *own* estimate of its camera pose: x from the
odometry of the feet, height and pitch from the leg encoders and the IMU. So the re-localized
ball carries the robot's own errors, not the simulator's truth; each ``Look`` says how far off
it was (estimate minus truth: the position in the odometry frame, and the range alone). A
ball that should be in view but is not found counts as a miss; close to the ball it leaves
the view, and odometry alone carries the last steps.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config import Config
from biped_cli.errors import ConfigError
from biped_cli.locomotion import kinematics as kin
from biped_cli.sim.scene import CameraPose, SceneRenderer, camera_matrices, well_in_view
from biped_cli.sim.walkworld import WalkWorld
from biped_cli.vision import features, ranging
from biped_cli.vision.localization import project


@dataclass(frozen=True)
class Look:
    """One look at the ball from the live camera."""

    t_s: float
    expected_in_view: bool
    found: bool
    ball_x_est_m: float | None  # in the odometry frame (the start ankle at 0)
    frame: np.ndarray  # RGB, for the film
    # Added for issue 19 (all default to None, so older callers are unaffected):
    ranging: str | None = None  # "camera model: size+ground", "depth buffer: depth", ...
    ball_y_est_m: float | None = None  # lateral, odometry frame
    ball_x_true_m: float | None = None  # the truth in the odometry frame
    ball_x_error_m: float | None = None  # estimate minus truth: ranging + pose + odometry
    range_est_m: float | None = None  # estimated camera -> ball centre, from the estimated pose
    range_true_m: float | None = None  # true camera -> true ball centre
    range_error_m: float | None = None  # range_est_m - range_true_m: the ranging error alone
    camera_est: CameraPose | None = None  # the pose the ball was ranged from
    camera_true: CameraPose | None = None  # where the camera really was
    window_px: tuple[int, int, int, int] | None = None  # u0, v0, w, h: found in this window

    def errors(self) -> dict:
        """The ranging record of this look for run.json / Walk.xlsx (JSON-ready)."""
        keys = ("ranging", "ball_y_est_m", "ball_x_true_m", "ball_x_error_m", "range_est_m",
                "range_true_m", "range_error_m")
        return {k: getattr(self, k) for k in keys}


def _rot_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@dataclass(frozen=True)
class Sighting:
    """What one look's frame showed: the ball's outline centre and radius in the frame's
    pixels (None: not found), the frame's RGB and depth buffer (a windowed look's: the
    window, the rest grey and at the far plane), and the window the ball was found in
    ((u0, v0, width, height) px; None: the whole frame was searched)."""

    centre_px: tuple[float, float] | None
    radius_px: float | None
    rgb: np.ndarray
    depth: np.ndarray
    window: tuple[int, int, int, int] | None = None


class LiveCamera:
    """The live torso camera's two look sizes (``walk.look_size_px`` for a near ball, the full
    frame beyond ``walk.look_full_size_beyond_m``), its renderer and the ball's reference
    prepared for each size; the thesis walk's eyes and the free walk's share it.

    With ``walk.look_window_radii`` > 0, a look that has a ball estimate renders and searches
    only a square window of its frame around the ball's predicted pixel (the frame's crop,
    ``sim.scene.window_projection``), and the whole frame in the same look if the window
    finds nothing (``sight``)."""

    def _open_camera(self, config: Config, reference_bgr: np.ndarray) -> None:
        w = config.walk
        self.near_cfg = dataclasses.replace(config.vision, image_width=w.look_size_px[0],
                                            image_height=w.look_size_px[1])
        self.far_cfg = config.vision  # full resolution for a far ball
        self.far_beyond_m = w.look_full_size_beyond_m
        self.window_rule = (w.look_window_radii, w.look_window_margin_px, w.look_window_px)
        self.renderer = SceneRenderer(self.far_cfg).__enter__()
        self.reference = {id(c): features.prepare_reference(reference_bgr, c)
                          for c in (self.near_cfg, self.far_cfg)}

    def window(self, cfg, view, proj, guess_xyz) -> tuple[int, int, int, int] | None:
        """The window (u0, v0, width, height px) of frame ``cfg`` around the predicted pixel
        of a ball centred at ``guess_xyz`` (seen from the estimated ``view``, ``proj``): the
        rule's radii times the predicted radius plus the margin on each side, within its
        (min, max) px; None without a rule, a prediction, or when it would be the frame."""
        radii, margin, (lo, hi) = self.window_rule
        if radii <= 0 or guess_xyz is None:
            return None
        px = project(guess_xyz, view, proj, cfg.image_width, cfg.image_height)
        depth = -float((view @ np.append(np.asarray(guess_xyz, float), 1.0))[2])
        if px is None or depth <= cfg.ball_radius_m:
            return None
        radius_px = proj[1, 1] * cfg.image_height / 2.0 * cfg.ball_radius_m / depth
        side = int(math.ceil(min(max(radii * radius_px + 2 * margin, lo), hi)))
        w, h = min(side, cfg.image_width), min(side, cfg.image_height)
        if (w, h) == (cfg.image_width, cfg.image_height):
            return None
        u0 = int(min(max(round(px[0] - w / 2.0), 0), cfg.image_width - w))
        v0 = int(min(max(round(px[1] - h / 2.0), 0), cfg.image_height - h))
        return u0, v0, w, h

    def sight(self, cfg, ball_xy, camera: tuple, window) -> Sighting:
        """Render the frame ``cfg`` from the true ``camera`` (eye, forward, up) with the ball
        at ``ball_xy`` (None: none), only ``window`` of it if given, and find the ball; a
        window without the whole ball in it falls back to the whole frame."""
        eye, fwd, up = (tuple(map(float, v)) for v in camera)
        pose = {"eye": eye, "target": tuple(np.add(eye, fwd)), "up": up}
        if window is not None:
            u0, v0, w, h = window
            shot = self.renderer.render(ball_xy, width=w, height=h, **pose,
                                        window=(u0, v0, cfg.image_width, cfg.image_height))
            # searched in place in a frame of its own size: the detector's outline model
            # takes the principal point at the frame's centre and its focal length from
            # the frame's height (the grey beyond the window gives it nothing to match)
            rgb = np.full((cfg.image_height, cfg.image_width, 3), 128, np.uint8)
            rgb[v0:v0 + h, u0:u0 + w] = shot.rgb
            det = self._detect(cfg, np.ascontiguousarray(rgb[..., ::-1]))
            if det is not None and _inside((det.centre_px[0] - u0, det.centre_px[1] - v0),
                                           det.radius_px, w, h):
                depth = np.ones((cfg.image_height, cfg.image_width), np.float32)
                depth[v0:v0 + h, u0:u0 + w] = shot.depth
                return Sighting(det.centre_px, det.radius_px, rgb, depth, window)
        shot = self.renderer.render(ball_xy, width=cfg.image_width, height=cfg.image_height,
                                    **pose)
        det = features.detect(self.reference[id(cfg)], shot.bgr, cfg)
        return Sighting(None if det is None else det.centre_px,
                        None if det is None else det.radius_px, shot.rgb, shot.depth)

    def _detect(self, cfg, bgr: np.ndarray):
        """The window's detection; None for a window of no texture (nothing to find there:
        the whole frame is searched next, and that search's errors are the look's)."""
        try:
            return features.detect(self.reference[id(cfg)], bgr, cfg)
        except ConfigError:
            return None

    def close(self) -> None:
        """Release the renderer's client."""
        self.renderer.__exit__(None, None, None)


class Eyes(LiveCamera):
    """The torso camera of one walk: renders, detects and localizes on request."""

    def __init__(self, config: Config, world: WalkWorld, reference_bgr: np.ndarray) -> None:
        self.world = world
        self._open_camera(config, reference_bgr)
        eye, fwd, up = world.camera_pose()
        pitch = world.torso_pitch()[0]
        # the camera relative to the hip (from the standing pose, in the torso's frame)
        self._eye0 = np.asarray(eye) - self._hip_true()
        self._fwd0, self._up0 = np.asarray(fwd), np.asarray(up)
        self._pitch0 = pitch
        # the odometry frame starts at the standing ankles (world x of their midpoint)
        self._odo_origin_x = 0.5 * (world.ankle_x("left") + world.ankle_x("right"))
        self.looks: list[Look] = []

    def _hip_true(self) -> np.ndarray:
        pos = self.world.link_position("left_hip_yaw_link")
        return np.array([pos[0], 0.0, pos[2]])

    def _estimated_camera(self, hip_x: float, hip_z: float, pitch: float) -> CameraPose:
        """Where the robot believes its camera is: the hip from odometry and leg FK, turned by
        the IMU's pitch."""
        r = _rot_y(pitch - self._pitch0)
        eye = np.array([hip_x, 0.0, hip_z]) + r @ self._eye0
        return CameraPose(tuple(eye.tolist()), tuple((r @ self._fwd0).tolist()),
                          tuple((r @ self._up0).tolist()), "estimated")

    def look(self, t_s: float, hip_x_est: float, hip_z_est: float, pitch: float,
             ball_x_guess: float | None) -> Look:
        """Render the live view, find the ball, localize it with the estimated camera."""
        eye, fwd, up = self.world.camera_pose()
        ball = self.world.ball_position()
        far = ball_x_guess is None or ball_x_guess - hip_x_est > self.far_beyond_m
        cfg = self.far_cfg if far else self.near_cfg
        est = self._estimated_camera(hip_x_est, hip_z_est, pitch)
        view, proj = camera_matrices(cfg, est)
        expected = ball_x_guess is not None and well_in_view(cfg, view, proj, (ball_x_guess, 0.0))
        guess = None if ball_x_guess is None else (ball_x_guess, 0.0, cfg.ball_radius_m)
        seen = self.sight(cfg, None if ball is None else (float(ball[0]), float(ball[1])),
                          (eye, fwd, up), self.window(cfg, view, proj, guess))
        found = None if seen.centre_px is None else ranging.range_ball(
            seen.centre_px, seen.radius_px, view, proj, cfg.image_width, cfg.image_height, cfg,
            seen.depth)
        true_cam = CameraPose(tuple(map(float, eye)), tuple(map(float, fwd)),
                              tuple(map(float, up)), "true")
        out = Look(t_s, expected, found is not None,
                   None if found is None else found.world_xyz_m[0], seen.rgb,
                   camera_est=est, camera_true=true_cam, window_px=seen.window,
                   **self._errors(found, ball, eye))
        self.looks.append(out)
        return out

    def _errors(self, found, ball, eye) -> dict:
        """Look's ranging fields: the estimate against the truth (None where unknown)."""
        if ball is None:
            return {}
        truth_x = float(ball[0]) - self._odo_origin_x
        out = {"ball_x_true_m": truth_x,
               "range_true_m": float(np.linalg.norm(np.asarray(ball) - np.asarray(eye)))}
        if found is not None:
            out.update(ranging=f"{found.method}: {found.cue}", ball_y_est_m=found.world_xyz_m[1],
                       ball_x_error_m=found.world_xyz_m[0] - truth_x, range_est_m=found.range_m,
                       range_error_m=found.range_m - out["range_true_m"])
        return out


def _inside(centre_px, radius_px: float, width: int, height: int) -> bool:
    """Whether a ball's outline lies wholly inside an image (a window's edge cuts none)."""
    (u, v), r = centre_px, radius_px
    return r <= u <= width - r and r <= v <= height - r


def hip_estimate(world: WalkWorld, ankle_x_est: float, pitch: float, leg) -> tuple[float, float]:
    """Hip x (odometry frame) and height (m) from a stance foot's estimated ankle, the leg's
    encoders and the IMU pitch; the ankle's height above the ground comes from the model."""
    g = world.geometry
    hip_x = ankle_x_est - kin.ankle_x(g, pitch, leg)
    return hip_x, g.foot_height_m + kin.ankle_below_hip(g, pitch, leg)
