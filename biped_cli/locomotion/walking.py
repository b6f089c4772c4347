"""One walk from standing to standing still: build the world, run the controller, score it.

The ball in the world is where it really is; the controller aims at where the robot saw
it (``seen_ball_x_m``). A walk is never reset or restored: a fall ends it.
"""

from __future__ import annotations

import time

import numpy as np

from biped_cli.config import Config
from biped_cli.locomotion.controller import WalkController
from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.records import TICK_FIELDS, WalkResult
from biped_cli.sim.walkworld import Motors, WalkWorld


def motors(config: Config) -> Motors:
    """The walk's motor settings from the config."""
    w = config.walk
    return Motors(w.position_gain, w.velocity_gain, w.max_joint_speed_rad_s)


def walk(config: Config, ref: Reference, ball_xy_m, seen_ball_x_m: float | None,
         slip_m: float, max_steps: int | None = None) -> WalkResult:
    """Walk towards the ball (true centre ``ball_xy_m``; None: no ball, walk ``max_steps``)."""
    cfg = config.walk
    radius = config.vision.ball_radius_m
    t0 = time.perf_counter()
    with WalkWorld(config.physics, motors(config), cfg.guide == "sagittal") as world:
        if ball_xy_m is not None:
            world.add_ball(float(ball_xy_m[0]), float(ball_xy_m[1]), radius, cfg.ball_mass_kg)
        target = None if seen_ball_x_m is None else seen_ball_x_m - radius - cfg.band_centre_m
        ctl = WalkController(world, ref, cfg, target, slip_m)
        ctl.ball_radius_m = radius
        ctl.max_steps = max_steps
        ball0, torso0 = world.ball_position(), world.torso_pose()[0][0]
        touched = False
        while ctl.tick():
            touched = touched or world.ball_touched()
        ball1 = world.ball_position()
        moved = 0.0 if ball0 is None else float(np.linalg.norm(ball1[:2] - ball0[:2]))
        gap = float("nan") if ball1 is None else float(
            ball1[0] - radius - world.leading_toe_x())
        rows = np.array(ctl.rows, dtype=float).reshape(-1, len(TICK_FIELDS))
        result = WalkResult(
            outcome="fell" if ctl.fall else "reached",
            fall_reason=ctl.fall,
            strides=ctl.strides if ctl.fall else ctl.strides[:-1],
            ticks={name: rows[:, i] for i, name in enumerate(TICK_FIELDS)},
            stop_gap_m=gap,
            distance_walked_m=float(world.torso_pose()[0][0] - torso0),
            ball_moved_m=moved,
            ball_touched=touched,
            end_speed_mps=world.torso_speed(),
            sim_s=world.sim_time_s,
            wall_s=time.perf_counter() - t0,
            foot_m=(world.geometry.ankle_to_toe_m, world.geometry.ankle_to_heel_m),
        )
    return result
