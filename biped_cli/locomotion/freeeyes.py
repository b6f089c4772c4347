"""The free walker's eyes: the torso camera's live view, searched and localized with the
robot's own estimate of where its camera is (x, y and heading from the odometry of the feet,
height and attitude from the encoders and the IMU).

The frame is rendered from where the camera really is; the ball found in it is localized
through the camera model at the *estimated* pose, so the ball's position carries the robot's
own errors, in the robot's own (odometry) frame. The range comes from the configured ranging
(``vision.ranging``): the camera model (the ball's apparent size and the ray through its centre
against the ground, at the estimated pose; the default), or the renderer's depth buffer, an
idealised range sensor, labelled so in every output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped_cli.config import Config
from biped_cli.locomotion.eyes import LiveCamera
from biped_cli.sim.freeworld import FreeWorld
from biped_cli.sim.scene import CameraPose, camera_matrices, well_in_view
from biped_cli.vision import ranging

RANGINGS = {"camera": "camera model (apparent size and ground ray at the estimated pose)",
            "depth": "depth buffer (an idealised range sensor)"}


@dataclass(frozen=True)
class FreeLook:
    """One look: when, whether the ball was expected in view and found, and where the robot
    then believes it is (odometry frame) against the truth (world frame)."""

    t_s: float
    expected_in_view: bool
    found: bool
    ball_est_xy_m: tuple[float, float] | None
    ball_true_xy_m: tuple[float, float] | None
    frame: np.ndarray  # RGB, for the film
    range_est_m: float | None = None  # camera to ball centre, as ranged
    range_true_m: float | None = None  # the true camera to the true ball centre

    @property
    def range_error_m(self) -> float | None:
        """The ranging error alone (estimate minus truth, m)."""
        if self.range_est_m is None or self.range_true_m is None:
            return None
        return self.range_est_m - self.range_true_m

    def record(self) -> dict:
        """The look as run.json has it."""
        est = None if self.ball_est_xy_m is None else [round(v, 4) for v in self.ball_est_xy_m]
        err = self.range_error_m
        return {"t_s": round(self.t_s, 3), "expected_in_view": self.expected_in_view,
                "found": self.found, "ball_est_xy_m": est,
                "range_error_m": None if err is None else round(err, 4)}


def _whole(centre_px, radius_px: float, cfg, cut_radii: float = 0.0) -> bool:
    """Whether a ball's image lies inside the frame, its outline past an edge by at most
    ``cut_radii`` of its radius (``free.look_cut_max_radii``)."""
    u, v = centre_px
    r = radius_px * (1.0 - cut_radii)
    return r <= u <= cfg.image_width - r and r <= v <= cfg.image_height - r


class FreeEyes(LiveCamera):
    """Renders, detects and localizes on request, for one free walk."""

    def __init__(self, config: Config, world: FreeWorld, reference_bgr: np.ndarray) -> None:
        self.world = world
        self.cut_radii = config.free.look_cut_max_radii
        self._open_camera(config, reference_bgr)
        eye, fwd, up = world.camera_pose()
        pos, rot, _, _ = world.base_state()
        # the camera in the torso frame (fixed on the torso)
        self.eye_t = rot.T @ (np.asarray(eye) - pos)
        self.fwd_t, self.up_t = rot.T @ np.asarray(fwd), rot.T @ np.asarray(up)
        self.looks: list[FreeLook] = []

    def estimated_camera(self, torso_pos: np.ndarray, torso_rot: np.ndarray) -> CameraPose:
        """The camera where the robot believes its torso is."""
        eye = torso_pos + torso_rot @ self.eye_t
        return CameraPose(tuple(eye.tolist()), tuple((torso_rot @ self.fwd_t).tolist()),
                          tuple((torso_rot @ self.up_t).tolist()), "estimated")

    def look(self, t_s: float, torso_pos: np.ndarray, torso_rot: np.ndarray,
             guess_xy: np.ndarray | None) -> FreeLook:
        """Render the live view, find the ball, localize it with the estimated camera (full
        size when the ball is thought far, or not yet seen)."""
        far = guess_xy is None or float(np.hypot(*(np.asarray(guess_xy) - torso_pos[:2]))) > (
            self.far_beyond_m)
        cfg = self.far_cfg if far else self.near_cfg
        eye, fwd, up = self.world.camera_pose()
        ball = self.world.ball_position()
        truth = None if ball is None else (float(ball[0]), float(ball[1]))
        view, proj = camera_matrices(cfg, self.estimated_camera(torso_pos, torso_rot))
        expected = guess_xy is not None and well_in_view(cfg, view, proj, guess_xy)
        guess = None if guess_xy is None else (*map(float, guess_xy), cfg.ball_radius_m)
        seen = self.sight(cfg, truth, (eye, fwd, up), self.window(cfg, view, proj, guess))
        est, found = None, seen.centre_px is not None
        if found and not _whole(seen.centre_px, seen.radius_px, cfg, self.cut_radii):
            found = False  # a ball cut by the frame's edge: its centre is not where it seems
        rng = None if not found else ranging.range_ball(
            seen.centre_px, seen.radius_px, view, proj, cfg.image_width, cfg.image_height, cfg,
            seen.depth)
        if rng is not None:
            est = (float(rng.world_xyz_m[0]), float(rng.world_xyz_m[1]))
        true_range = None if ball is None or rng is None else float(
            np.linalg.norm(np.asarray(ball) - np.asarray(eye)))
        out = FreeLook(t_s, expected, est is not None, est, truth, seen.rgb,
                       None if rng is None else float(rng.range_m), true_range)
        self.looks.append(out)
        return out
