"""One free walk to the ball (biped12, no guide): look, turn to search if need be, walk on
its own feet toward the ball re-localizing it at every touchdown, stop facing it, score.

The task (stop pose, search, fall test, scoring) is handed the world and the controller (a
``protocol.Controller``: ``FreeWalker.command`` turns ``freesense`` readings into
``protocol.Targets``); the controller sees only sensor readings. The stop aims the leading toes
``free.stop_aim_m`` short of the ball's surface, the feet side by side, facing the ball. A
ball never found, or missed at ``walk.lost_after_misses`` touchdowns in a row while it should
be in view, is lost: the robot stops where it is. A fall ends the walk; nothing is ever reset.
"""

# size: the mission's one loop and its scoring over one world

from __future__ import annotations

import math
import time
import zlib

import numpy as np

from biped_cli.config import Config
from biped_cli.locomotion import footsteps as fs
from biped_cli.locomotion.bodymodel import BodyModel
from biped_cli.locomotion.freeeyes import FreeEyes
from biped_cli.locomotion.freesense import Estimator, Senses, tilt
from biped_cli.locomotion.freewalk import FreeWalker, walking_heights
from biped_cli.locomotion.lipm import omega
from biped_cli.locomotion.protocol import MOVED_M, Outcome
from biped_cli.locomotion.records import FreeStride, FreeWalkResult
from biped_cli.sim import stability
from biped_cli.sim.freeworld import FreeWorld
from biped_cli.sim.model import OTHER
from biped_cli.sim.walkworld import Motors

PUSH_S = 0.1  # a push lasts this long (s)
SIGHTINGS = 2  # the ball's estimate is the mean of this many latest sightings
STAGE_CODES = ("stand", "search", "walk", "settle", "done")


def stop_pose(frame_xy, ball_xy, reach_m: float) -> tuple[float, float, float]:
    """Where the walking frame stops: ``reach_m`` short of the ball's centre on the line from
    the frame, facing the ball."""
    d = np.asarray(ball_xy, float) - np.asarray(frame_xy, float)
    dist = float(np.hypot(*d))
    u = d / dist if dist > 1e-9 else np.array([1.0, 0.0])
    p = np.asarray(ball_xy, float) - reach_m * u
    return float(p[0]), float(p[1]), math.atan2(u[1], u[0])


def draw_push(seed: int, impulse_ns: float, t0_s: float) -> dict:
    """A push's time, direction and force, drawn from the seed alone."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(b"free/push")]))
    t = float(t0_s + rng.uniform(0.5, 4.0))
    deg = float(rng.uniform(0.0, 360.0))
    return {"time_s": round(t, 4), "direction_deg": round(deg, 2), "impulse_ns": impulse_ns,
            "duration_s": PUSH_S, "force_n": round(impulse_ns / PUSH_S, 4)}


class FreeMission:
    """The task of one free walk, handed the world, the controller and the eyes."""

    def __init__(self, config: Config, world: FreeWorld, eyes: FreeEyes | None,
                 seed: int) -> None:
        fc = config.free
        self.cfg, self.fc, self.wc = config, fc, config.walk
        self.world = world
        g = world.geometry
        self.body = BodyModel(world.mass_layout(), g.thigh_m, g.shank_m)
        feet0 = world.feet()
        self.ankle_h = float(feet0["left"].ankle_m[2])
        start = {s: fs.Footstep(s, float(f.ankle_m[0]), float(f.ankle_m[1]), 0.0)
                 for s, f in feet0.items()}
        rng = np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(b"free/sense")]))
        self.senses = Senses(world, fc, rng)
        dt = world.physics.time_step_s
        _, z_c = walking_heights(self.body, fc, self.ankle_h)
        self.est = Estimator(self.body, start, self.ankle_h, dt, omega(z_c))
        self.ctl = FreeWalker(self.body, self.est, fc, dt, float(world.base_state()[0][2]),
                              g.thigh_m, g.shank_m)
        self.eyes = eyes
        self.touched = False
        self.timed_out = False
        self.ticks = 0
        self.reach_m = config.vision.ball_radius_m + fc.stop_aim_m + g.ankle_to_toe_m
        self.ball_est: np.ndarray | None = None
        self.sightings: list = []
        self.misses, self.lost, self.turned, self.searches = 0, False, 0.0, 0
        self.mode = "stand"
        self.strides = [FreeStride(0, "left", 0.0)]
        self.rows: list[list[float]] = []
        self.stages: list[str] = []
        self.film: list = []
        self.next_frame_s = 0.0
        self.push: dict | None = None
        self.fall: str | None = None
        self.policy = None  # an approach policy, consulted at every touchdown (issue 17)
        self.halt = False  # set by the policy: end the loop here (the walk goes on elsewhere)

    # ---------------------------------------------------------------- looking
    def frame_xy(self) -> np.ndarray:
        """Where the robot believes its feet's midpoint is."""
        f = self.est.feet
        return 0.5 * (f["left"].xy + f["right"].xy)

    def look(self) -> bool:
        """Look from the live camera; re-aim on a found ball; True if found."""
        if self.eyes is None:
            return False
        seen = self.eyes.look(self.world.sim_time_s, self.est.torso_pos, self.est.torso_rot,
                              self.ball_est)
        rec = self.strides[-1]
        rec.looked, rec.ball_found = True, seen.found
        if seen.found:
            self.misses = 0
            # the mean of the last two sightings: the torso sways toward each stance foot in
            # turn, and the two feet's odometry errors alternate with it
            self.sightings = self.sightings[-(SIGHTINGS - 1):] + [seen.ball_est_xy_m]
            self.ball_est = np.mean(self.sightings, axis=0)
            self.ctl.set_target(stop_pose(self.frame_xy(), self.ball_est, self.reach_m))
        elif seen.expected_in_view:
            self.misses += 1
            if self.misses >= self.wc.lost_after_misses:
                self.lost = True
                self._stop_here()
        return seen.found

    def _stop_here(self) -> None:
        f = self.est.feet[self.ctl.support]
        self.ctl.set_target(fs.frame_of(f, self.fc.stance_width_m))

    def _search_turn(self) -> bool:
        """Turn in place to the next search heading: one step to the left, then back past
        the start to one step to the right, then on to the right round to where the left
        look was; False when every heading has been looked at."""
        step = math.radians(self.fc.search_turn_deg)
        n = int(math.ceil(2 * math.pi / step - 1e-9))  # headings in a full turn
        offsets = [step] + [-k * step for k in range(1, n - 1)]
        if self.searches >= len(offsets):
            return False
        prev = 0.0 if self.searches == 0 else offsets[self.searches - 1]
        turn = offsets[self.searches] - prev
        self.searches += 1
        self.turned += abs(turn)
        x, y, yaw = fs.frame_of(self.est.feet[self.ctl.support], self.fc.stance_width_m)
        self.ctl.set_target((x, y, yaw + turn))
        self.mode = "search"
        return True

    # ---------------------------------------------------------------- the loop
    def run(self, push_ns: float | None, seed: int) -> None:
        """Tick until the walk has ended (stopped, fell, lost, timed out)."""
        w, ctl, fc = self.world, self.ctl, self.fc
        if push_ns:
            self.push = draw_push(seed, push_ns, fc.stand_s)
        pushed = False
        while True:
            r = self.senses.read()
            if self.mode == "stand" and ctl.t >= fc.stand_s:
                self._first_look()
            w.drive(ctl.command(r).angles_rad)
            if self.push and not pushed and w.sim_time_s >= self.push["time_s"]:
                a = math.radians(self.push["direction_deg"])
                f = self.push["force_n"]
                w.push(np.array([f * math.cos(a), f * math.sin(a), 0.0]),
                       int(round(PUSH_S / w.physics.time_step_s)))
                pushed = True
            w.step()
            self._record(r)
            if self._fallen():
                return
            if ctl.landed_now:
                self._landed()
                if self.halt:
                    return
            if ctl.done:
                if self.mode == "search" and not self.look():
                    if not self._search_turn():
                        self.lost = True
                        return
                elif self.mode == "search":
                    self.mode = "walk"
                elif self.mode == "walk":
                    return
            if w.sim_time_s > fc.max_walk_s:
                self.timed_out = True
                return

    def _first_look(self) -> None:
        self.mode = "walk"
        if not self.look():
            self.ctl.set_target(fs.frame_of(self.est.feet["right"], self.fc.stance_width_m))
            if not self._search_turn():
                self.lost = True

    def _landed(self) -> None:
        ctl, w = self.ctl, self.world
        ev = ctl.events[-1]
        rec = self.strides[-1]
        feet = w.feet()
        f = feet[ev.side]
        rec.end_s = ev.t_s
        rec.foot_true = (float(f.ankle_m[0]), float(f.ankle_m[1]),
                         math.degrees(tilt(f.rotation)[2]))
        rec.foot_est = (ev.estimate.x, ev.estimate.y, math.degrees(ev.estimate.yaw))
        other = feet[OTHER[ev.side]].ankle_m
        rec.step_m = float(np.hypot(*(f.ankle_m[:2] - other[:2])))
        rec.adjusted_m = ev.adjusted_m
        self.strides.append(FreeStride(len(self.strides), ctl.swing, ev.t_s))
        if self.mode == "walk" and not self.lost:
            self.look()
        if self.ball_est is not None and ctl.target is not None:
            rec.est_gap_m = float(np.hypot(*(np.asarray(ctl.target[:2]) - self.frame_xy())))
        if self.policy is not None and self.mode == "walk" and not self.lost:
            self.halt = self.policy.touchdown(self)

    def _fallen(self) -> bool:
        w, wc = self.world, self.wc
        pos, rot, _, _ = w.base_state()
        roll, pitch, _ = tilt(rot)
        why = None
        if pos[2] < wc.fall_min_torso_z_m:
            why = f"torso origin at {pos[2]:.2f} m"
        elif max(abs(roll), abs(pitch)) > math.radians(wc.fall_max_pitch_deg):
            why = f"torso tilted {math.degrees(max(abs(roll), abs(pitch))):.0f} deg"
        else:
            other = w.foot_loads(support=False).other_link
            why = None if other is None else f"{other} on the ground"
        if why is not None:
            self.fall = why
            self.strides[-1].fell = True
            self.strides[-1].end_s = w.sim_time_s
        return why is not None

    def _record(self, r) -> None:
        """Every ``walk.tick_decimation``-th physics step, one row of ticks (no I/O); the
        film's frames; whether the ball is touched (every step)."""
        w, ctl = self.world, self.ctl
        self.touched = self.touched or w.ball_touched()
        self.ticks += 1
        if (self.ticks - 1) % self.wc.tick_decimation:
            return
        pos, rot, _, _ = w.base_state()
        roll, pitch, yaw = (math.degrees(a) for a in tilt(rot))
        com, _ = w.com()
        feet = w.feet()
        total = sum(f.force_n for f in feet.values())
        cop = sum((f.cop_m * f.force_n for f in feet.values() if f.cop_m is not None),
                  np.zeros(3)) / total if total > 0 else np.full(3, np.nan)
        margin = self._margin(feet, cop) if total > 0 else float("-inf")
        rec = self.strides[-1]
        if ctl.stage == "walk":
            rec.min_zmp_margin_m = min(rec.min_zmp_margin_m, margin)
            rec.max_tilt_deg = max(rec.max_tilt_deg, abs(roll), abs(pitch))
        ball = w.ball_position()
        bx, by = (np.nan, np.nan) if ball is None else (ball[0], ball[1])
        q = w.joint_angles_rad()
        cmd = ctl.last_command
        stage = self.mode if ctl.stage == "walk" else ctl.stage
        self.stages.append(stage)
        self.rows.append(
            [w.sim_time_s, pos[0], pos[1], pos[2], roll, pitch, yaw, com[0], com[1],
             self.est.com[0], self.est.com[1], cop[0], cop[1], *ctl.zmp_ref_now,
             margin, feet["left"].force_n, feet["right"].force_n, bx, by]
            + [math.degrees(cmd.get(n, 0.0)) for n in w.joint_names]
            + [math.degrees(q[n]) for n in w.joint_names])
        gif = self.wc.gif_fps
        if gif > 0 and w.sim_time_s >= self.next_frame_s:
            self.next_frame_s = w.sim_time_s + 1.0 / gif
            width, height = self.wc.gif_size_px
            last = self.eyes.looks[-1].frame if self.eyes and self.eyes.looks else None
            self.film.append((w.sim_time_s, w.render_follow(width, height), last))

    def _margin(self, feet, cop) -> float:
        """The CoP's distance inside the support polygon of the loaded soles (m, + inside)."""
        g = self.world.geometry
        loaded = [(f.ankle_m, f.rotation) for f in feet.values()
                  if f.force_n > self.wc.touchdown_force_n / 4]
        if not loaded:
            return float("-inf")
        hull = stability.sole_polygon(loaded, g.ankle_to_toe_m, g.ankle_to_heel_m,
                                      FOOT_HALF_WIDTH_M)
        return float(stability.signed_distance(cop[:2], hull))


FOOT_HALF_WIDTH_M = 0.045  # the sole is 0.09 m wide (Table 3.1)
TICK_FIELDS_HEAD = (
    "t_s", "torso_x_m", "torso_y_m", "torso_z_m", "torso_roll_deg", "torso_pitch_deg",
    "torso_yaw_deg", "com_x_m", "com_y_m", "com_est_x_m", "com_est_y_m", "zmp_x_m", "zmp_y_m",
    "zmp_ref_x_m", "zmp_ref_y_m", "zmp_margin_m", "force_left_n", "force_right_n",
    "ball_x_m", "ball_y_m",
)  # fmt: skip


def tick_fields(joint_names) -> tuple[str, ...]:
    """The free walk's ticks.csv columns."""
    return (TICK_FIELDS_HEAD + tuple(f"cmd_{n}_deg" for n in joint_names)
            + tuple(f"q_{n}_deg" for n in joint_names))


def motors(config: Config) -> Motors:
    """The free walk's motor settings."""
    f = config.free
    return Motors(f.position_gain, f.velocity_gain, f.max_joint_speed_rad_s)


def free_walk(config: Config, ball_xy, reference_bgr: np.ndarray | None,
              push_ns: float | None = None) -> FreeWalkResult:
    """The whole free walk toward the ball at ``ball_xy`` (world, m)."""
    t0 = time.perf_counter()
    seed = config.run.seed
    with FreeWorld(config.physics, motors(config), "biped12",
                   config.free.spinning_friction) as world:
        world.add_ball(float(ball_xy[0]), float(ball_xy[1]), config.vision.ball_radius_m,
                       config.walk.ball_mass_kg)
        eyes = None if reference_bgr is None else FreeEyes(config, world, reference_bgr)
        mission = FreeMission(config, world, eyes, seed)
        ball0 = world.ball_position()
        torso0 = world.base_state()[0]
        try:
            mission.run(push_ns, seed)
        finally:
            if eyes is not None:
                eyes.close()
        return _score(config, world, mission, ball0, torso0, mission.touched, t0)


def _score(config, world, m: FreeMission, ball0, torso0, touched, t0) -> FreeWalkResult:
    """The walk's result from the world's truth and the mission's records."""
    radius = config.vision.ball_radius_m
    g = world.geometry
    ball1 = world.ball_position()
    moved = float(np.linalg.norm(ball1[:2] - ball0[:2]))
    feet = world.feet()
    pos, rot, _, _ = world.base_state()
    heading = tilt(rot)[2]
    mid = 0.5 * (feet["left"].ankle_m[:2] + feet["right"].ankle_m[:2])
    to_ball = ball1[:2] - mid
    h = np.array([math.cos(heading), math.sin(heading)])
    toe = max(float(h @ (f.ankle_m[:2] - mid)) for f in feet.values()) + g.ankle_to_toe_m
    gap = float(h @ to_ball) - toe - radius
    err = math.degrees(fs.wrap(math.atan2(to_ball[1], to_ball[0]) - heading))
    lo, hi = config.walk.stop_band_m
    if m.fall is not None:
        outcome, reason = Outcome.FELL, m.fall
    elif m.lost:
        outcome = Outcome.BALL_LOST
        reason = ("the ball was not found in a full turn" if m.ball_est is None else
                  "the ball was lost from view on the way; the robot stopped")
    elif m.timed_out:
        outcome, reason = Outcome.MISSED, f"not stopped after free.max_walk_s = " \
                                          f"{config.free.max_walk_s} s"
    elif moved > MOVED_M or not lo <= gap <= hi:
        outcome, reason = Outcome.MISSED, None
    else:
        outcome, reason = Outcome.REACHED, None
    rows = np.array(m.rows, dtype=float).reshape(-1, len(tick_fields(world.joint_names)))
    names = tick_fields(world.joint_names)
    return FreeWalkResult(
        outcome=outcome, reason=reason,
        strides=m.strides if m.fall else m.strides[:-1],
        ticks={n: rows[:, i] for i, n in enumerate(names)}, stages=m.stages,
        stop_gap_m=gap, heading_error_deg=err, ball_moved_m=moved, ball_touched=touched,
        distance_walked_m=float(np.hypot(*(pos[:2] - torso0[:2]))),
        sim_s=world.sim_time_s, wall_s=time.perf_counter() - t0,
        looks=[] if m.eyes is None else [k.record() for k in m.eyes.looks], film=m.film,
        push=m.push, turned_deg=math.degrees(m.turned),
        foot_m=(g.ankle_to_toe_m, g.ankle_to_heel_m, FOOT_HALF_WIDTH_M))
