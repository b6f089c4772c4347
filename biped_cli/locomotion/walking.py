"""One walk from standing to standing still: build the world, hand it and the controller to
the task (``locomotion.task``), watch the ball; the task scores the stop.

The ball in the world is where it really is; the controller aims at where the robot saw it
(``seen_ball_x_m``), and, with ``walk.relocalize``, at where it sees it again from the live
camera at every touchdown (``locomotion.eyes``). A ball that should be in view but is missed
``walk.lost_after_misses`` times in a row is lost: the robot stops at its next step and the
walk ends ``ball_lost``. A walk is never reset or restored: a fall ends it. With
``walk.kick``, a reached stop is followed by the kick (``locomotion.kick``); the stop is
scored before it.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from biped_cli.config import Config
from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.eyes import Eyes, hip_estimate
from biped_cli.locomotion.film import FilmCrew, PendingFilm
from biped_cli.locomotion.kick import kick
from biped_cli.locomotion.protocol import Outcome
from biped_cli.locomotion.records import WalkResult
from biped_cli.locomotion.task import ThesisWalk
from biped_cli.sim.model import PITCH_JOINTS
from biped_cli.sim.walkworld import Motors, WalkWorld

# the film's view: 2 m away, behind the robot's right shoulder (50 deg round from its side), so the
# legs part, the ball ahead is in view and the kick shows (from the side the far leg hides)
FILM_VIEW = {"distance_m": 2.0, "azimuth_deg": -50.0, "ahead_m": 0.5}


def motors(config: Config) -> Motors:
    """The walk's motor settings from the config."""
    w = config.walk
    return Motors(w.position_gain, w.velocity_gain, w.max_joint_speed_rad_s)


class Watch:
    """Re-localization at each touchdown, and the frames of the film."""

    def __init__(self, config: Config, task: ThesisWalk,
                 reference_bgr: np.ndarray | None) -> None:
        self.cfg, self.task, self.world = config.walk, task, task.world
        self.radius = config.vision.ball_radius_m
        self.eyes = None if reference_bgr is None else Eyes(config, task.world, reference_bgr)
        self.misses, self.lost = 0, False
        self.seen_strides = 1
        self.film: list[tuple[float, np.ndarray, np.ndarray | None]] = []
        self.next_frame_s = 0.0
        # the frames are drawn by a second process while this one steps (locomotion.film)
        self.crew = None if self.cfg.gif_fps <= 0 else FilmCrew(
            config, motors(config), self.cfg.guide_mode == "sagittal", _ball_xy(task.world),
            self.eyes is not None, FILM_VIEW)

    def after_tick(self) -> None:
        """Look again after a touchdown; keep a side-view frame every ``1 / gif_fps`` s."""
        strides, t = self.task.strides, self.world.sim_time_s
        if self.eyes is not None and len(strides) > self.seen_strides:
            self.seen_strides = len(strides)
            self._look(t)
        if self.crew is not None and t >= self.next_frame_s:
            self.next_frame_s = t + 1.0 / self.cfg.gif_fps
            # the camera panel is live (it sees the first look, a push, the kick)
            camera = None
            if self.eyes is not None:
                eye, fwd, up = self.world.camera_pose()
                ball = _ball_xy(self.world)
                camera = (ball, tuple(eye), tuple(np.add(eye, fwd)), tuple(up))
            self.crew.shoot(t, self.world.pose(), camera)

    def developed(self) -> list | PendingFilm:
        """The film, once, at the walk's end: the crew's frames still being drawn (the crew is
        the returned film's to end), or the empty list of a walk without one."""
        if self.crew is None:
            return self.film
        film, self.crew = PendingFilm(self.crew), None
        return film

    def _look(self, t: float) -> None:
        ctl, gap = self.task.ctl, self.cfg.aim_gap_m
        landed = self.task.strides[-2]
        if ctl.stage != "walk" or ctl.target is None:
            return
        q = self.world.joint_angles_rad()
        pitch = self.world.torso_pitch()[0]
        leg = {j: q[f"{landed.leg}_{j}"] for j in PITCH_JOINTS}
        hip_x, hip_z = hip_estimate(self.world, ctl.odo.ankle[landed.leg], pitch, leg)
        look = self.eyes.look(t, hip_x, hip_z, pitch, ctl.target + gap + self.radius)
        landed.ball_found = look.found
        if look.found:
            self.misses = 0
            ctl.aim(look.ball_x_est_m - self.radius - gap)
            landed.est_distance_m = ctl.target + gap - ctl.odo.toe_x
        elif look.expected_in_view:
            self.misses += 1
            if self.misses >= self.cfg.lost_after_misses:
                self.lost = True
                ctl.aim(ctl.odo.toe_x)  # stop safely at the next step

    def close(self) -> None:
        """Release the camera's renderer and end the film's process."""
        if self.eyes is not None:
            self.eyes.close()
        if self.crew is not None:
            self.crew.close()


def _ball_xy(world: WalkWorld) -> tuple[float, float] | None:
    ball = world.ball_position()
    return None if ball is None else (float(ball[0]), float(ball[1]))


def walk(config: Config, ref: Reference, ball_xy_m, seen_ball_x_m: float | None,
         slip_m: float, max_steps: int | None = None,
         reference_bgr: np.ndarray | None = None) -> WalkResult:
    """Walk towards the ball (true centre ``ball_xy_m``; None: no ball, walk ``max_steps``);
    with ``reference_bgr`` (the ball's reference image) the live camera re-localizes it."""
    cfg = config.walk
    radius = config.vision.ball_radius_m
    t0 = time.perf_counter()
    with WalkWorld(config.physics, motors(config), cfg.guide_mode == "sagittal") as world:
        if ball_xy_m is not None:
            world.add_ball(float(ball_xy_m[0]), float(ball_xy_m[1]), radius, cfg.ball_mass_kg)
        target = None if seen_ball_x_m is None else seen_ball_x_m - radius - cfg.aim_gap_m
        task = ThesisWalk(world, ref, cfg, slip_m, target, radius, max_steps)
        watch = Watch(config, task,
                      reference_bgr if cfg.relocalize and ball_xy_m is not None else None)
        kicked = None
        try:
            task.run(watch.after_tick)
            looks = [] if watch.eyes is None else [
                {"t_s": k.t_s, "expected_in_view": k.expected_in_view, "found": k.found,
                 "ball_x_est_m": k.ball_x_est_m,
                 "window_px": None if k.window_px is None else list(k.window_px)}
                for k in watch.eyes.looks]
            result = task.score(watch.lost, looks, watch.film, t0)
            if cfg.kick and result.outcome is Outcome.REACHED:
                kicked = kick(task, cfg, watch.after_tick)
            film = watch.developed()  # read (and waited for) when walk.gif is written
        finally:
            watch.close()
        if kicked is not None:  # the ticks and the clocks run on through the kick
            result = dataclasses.replace(
                result, kick=kicked, sim_s=world.sim_time_s, wall_s=time.perf_counter() - t0,
                ticks=task.ticks())
    return dataclasses.replace(result, film=film)
