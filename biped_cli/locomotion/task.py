"""The thesis walk's task: handed the world and a controller, it runs the walk.

Per physics step it reads the sensors (``sensing.read``), asks the controller for targets
(``protocol.Controller``), drives and steps the world, records the tick and tests for a fall
(``falls``). At each landing the controller reports, the task records the stride (the
controller's estimates beside the simulator's truth), and it owns the stop decision the
controller asks for at every landing (``should_stop``: stop where the gap after stopping now
is nearer the band centre than after one more typical step). The walk ends when the robot
stands still (settled, or ``walk.settle_max_s``), falls, or walks past ``walk.max_walk_s``;
``score`` then turns the world's truth and the records into the ``records.WalkResult``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from biped_cli.config.walk import WalkConfig
from biped_cli.locomotion import kinematics as kin
from biped_cli.locomotion.controller import Progress, WalkController
from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.falls import fall_reason
from biped_cli.locomotion.protocol import MOVED_M, Outcome, Targets
from biped_cli.locomotion.records import STAGES, TICK_FIELDS, StrideRecord, WalkResult
from biped_cli.locomotion.sensing import OTHER, Readings, read
from biped_cli.sim import soles
from biped_cli.sim.model import JOINT_NAMES
from biped_cli.sim.walkworld import WalkWorld

DEGREES = [i for i, name in enumerate(TICK_FIELDS) if name.endswith("_deg")]
MARGIN = TICK_FIELDS.index("zmp_margin_m")


class ThesisWalk:
    """One thesis walk on one world: the loop, the stop decision, the fall test, the records."""

    def __init__(self, world: WalkWorld, ref: Reference, cfg: WalkConfig, slip_m: float,
                 target_toe_x: float | None, ball_radius_m: float,
                 max_steps: int | None = None) -> None:
        self.world, self.cfg = world, cfg
        self.ball_radius_m, self.max_steps = ball_radius_m, max_steps
        self.ctl = WalkController(ref, cfg, world.geometry, world.physics.time_step_s, slip_m,
                                  self.should_stop)
        self.ctl.aim(target_toe_x)
        self.strides = [StrideRecord(0, "left", cfg.stand_s)]
        self.rows: list[list[float]] = []
        self._soles: list[tuple] = []  # per tick: ZMP x, the loaded soles, stride or -1
        self.fall: str | None = None
        self.touched = False  # the ball touched during the walk (before any kick)
        self._cmd = dict.fromkeys(JOINT_NAMES, 0.0)
        self._ball0, self._torso0_x = world.ball_position(), world.torso_pose()[0][0]

    # ---------------------------------------------------------------- decisions
    def should_stop(self, p: Progress) -> bool:
        """Stop at this landing if the gap after stopping now is nearer the band centre than
        after one more typical step (odometry estimate plus the calibrated stop carry)."""
        if self.max_steps is not None and p.steps >= self.max_steps:
            return True
        if p.aim_toe_x_m is None or not p.ramped:
            return False
        now = p.toe_x_m + self.cfg.stop_carry_m
        return abs(now - p.aim_toe_x_m) <= abs(now + p.typical_step_m - p.aim_toe_x_m)

    def gap_estimate_m(self) -> float | None:
        """The robot's estimate of its leading toe to the ball's surface (m), or None."""
        target = self.ctl.target
        return None if target is None else target + self.cfg.aim_gap_m - self.ctl.odo.toe_x

    def _settled(self) -> bool:
        still = self.ctl.still_s
        return still is not None and (
            (still > 0.2 and self.world.torso_speed() < self.cfg.settle_speed_mps)
            or still >= self.cfg.settle_max_s)

    # ---------------------------------------------------------------- the loop
    def run(self, after_tick: Callable[[], None] = lambda: None) -> None:
        """Walk until the robot stands still, falls or runs out of time."""
        while self.tick():
            self.touched = self.touched or self.world.ball_touched()
            after_tick()

    def tick(self) -> bool:
        """One control step and one physics step; False when the walk is over."""
        w, c = self.world, self.cfg
        r = read(w)
        settled = self._settled()  # on the stillness before this tick
        targets = self.ctl.command(r)  # its balance filters run on this tick's readings
        if settled:
            return False
        pos = w.torso_position()
        if self.ctl.landed_now is not None:
            self._landed(pos)
        self._drive(targets)
        w.step()
        self._record(r.t_s, r, pos)
        if self._fallen(r, pos, r.t_s):
            return False
        return not (self.ctl.stage == "walk" and r.t_s > c.max_walk_s)

    def hold(self, pose: dict[str, kin.Leg], stage: str) -> bool:
        """One step holding ``pose`` (URDF, per side) with the balance terms, as ``stage`` (the
        kick's); False on a fall."""
        w = self.world
        r = read(w)
        pos = w.torso_position()
        self._drive(self.ctl.hold(r, pose, stage))
        w.step()
        self._record(w.sim_time_s, r, pos)
        return not self._fallen(r, pos, None)

    def stance(self) -> tuple[str, float]:
        """The controller's stance now: the leading leg and its FK lead (m) (the kick's plan)."""
        return self.ctl.stance(read(self.world))

    def progress(self) -> Progress:
        """The controller's estimate of where it is and where it aims (the kick's plan)."""
        return self.ctl.progress()

    def _drive(self, targets: Targets) -> None:
        self._cmd.update(targets.angles_rad)
        self.world.drive(targets.angles_rad, targets.rates_rad_s)

    def _landed(self, pos) -> None:
        """Close the stride that just landed (estimates and truth) and open the next."""
        w, td = self.world, self.ctl.touchdown
        rec = self.strides[-1]
        rec.end_s, rec.torso_x_m = td.t_s, float(pos[0])
        rec.step_odo_m = td.step_odo_m
        rec.step_m = w.ankle_x(td.leg) - w.ankle_x(OTHER[td.leg])
        foot = w.link_position(f"{td.leg}_foot")
        rec.foot_xy_m = (w.ankle_x(td.leg), float(foot[1]))
        gap = self.gap_estimate_m()
        if gap is not None:
            rec.est_distance_m = gap
        ball = w.ball_position()
        rec.true_distance_m = (float("nan") if ball is None else
                               float(ball[0] - self.ball_radius_m - w.leading_toe_x()))
        self.strides.append(StrideRecord(td.index, td.next_leg, td.t_s))

    def _fallen(self, r: Readings, pos, t_end: float | None) -> bool:
        c = self.cfg
        self.fall = fall_reason(r.loads.other_link, float(pos[2]), r.pitch,
                                c.fall_min_torso_z_m, c.fall_max_pitch_deg)
        if self.fall is not None and t_end is not None:
            self.strides[-1].fell, self.strides[-1].end_s = True, t_end
        return self.fall is not None

    def _record(self, t: float, r: Readings, pos) -> None:
        ctl, loads, rec = self.ctl, r.loads, self.strides[-1]
        zmp = loads.zmp_x()
        pitch_deg = math.degrees(r.pitch)
        counted = ctl.stage == "walk" and zmp is not None
        if counted:
            rec.max_pitch_deg = max(rec.max_pitch_deg, abs(pitch_deg))
        # the ZMP margin of every tick is found when the ticks are read (``_margins``)
        self._soles.append((zmp, loads.soles, len(self.strides) - 1 if counted else -1))
        cmd, q = self._cmd, r.q
        self.rows.append(  # angles in rad here, in degrees when the ticks are read (``ticks``)
            [t, ctl.phase, STAGES[ctl.stage], pos[0], pos[2], r.pitch,
             float("nan") if zmp is None else zmp, float("nan"), loads.force["left"],
             loads.force["right"], float(ctl.contact["left"].loaded),
             float(ctl.contact["right"].loaded), *self._ball_xy()]
            + [cmd[n] for n in JOINT_NAMES] + [q[n] for n in JOINT_NAMES])

    def _ball_xy(self) -> tuple[float, float]:
        """Simulation truth for the records: the ball's centre (m), nan without a ball."""
        return self.world.ball_xy() or (float("nan"),) * 2

    def score(self, lost: bool, looks: list, film: list, t0: float) -> WalkResult:
        """The walk's result from the world's truth and the records (``lost``: the eyes lost
        the ball; ``t0``: the walk's start on the wall clock)."""
        w, radius = self.world, self.ball_radius_m
        ball0, ball1 = self._ball0, w.ball_position()
        moved = 0.0 if ball0 is None else float(np.linalg.norm(ball1[:2] - ball0[:2]))
        gap = float("nan") if ball1 is None else float(ball1[0] - radius - w.leading_toe_x())
        fell = self.fall is not None
        outcome = Outcome.FELL if fell else (Outcome.BALL_LOST if lost else Outcome.REACHED)
        lo, hi = self.cfg.stop_band_m
        if outcome is Outcome.REACHED and ball0 is not None and (
                moved > MOVED_M or not lo <= gap <= hi):
            outcome = Outcome.MISSED  # it stopped, but not in front of an untouched ball
        reason = self.fall
        if reason is not None and abs(roll := w.torso_roll_deg()) > 10.0:
            reason += f", torso rolled {abs(roll):.0f} deg sideways"  # no ankle roll to catch it
        return WalkResult(
            outcome=outcome, fall_reason=reason,
            strides=self.strides if fell else self.strides[:-1], ticks=self.ticks(),
            stop_gap_m=gap, distance_walked_m=float(w.torso_pose()[0][0] - self._torso0_x),
            ball_moved_m=moved, ball_touched=self.touched, end_speed_mps=w.torso_speed(),
            sim_s=w.sim_time_s, wall_s=time.perf_counter() - t0,
            foot_m=(w.geometry.ankle_to_toe_m, w.geometry.ankle_to_heel_m), looks=looks,
            film=film)

    def _margins(self) -> np.ndarray:
        """Every tick's ZMP margin (m) from its soles, all at once (``sim.soles``); each
        stride's least margin over its walking ticks with a ZMP is set from them."""
        zmps, states, strides = zip(*self._soles) if self._soles else ((), (), ())
        margins = soles.sagittal_margins(zmps, states, self.world.sole_box)
        least: dict[int, float] = {}
        for k, m in zip(strides, margins.tolist()):
            if k >= 0:
                least[k] = min(least.get(k, float("inf")), m)
        for k, m in least.items():
            self.strides[k].min_zmp_margin_m = m
        return margins

    def ticks(self) -> dict[str, np.ndarray]:
        """The recorded ticks as columns (``records.TICK_FIELDS``)."""
        rows = np.array(self.rows, dtype=float).reshape(-1, len(TICK_FIELDS))
        rows[:, MARGIN] = self._margins()
        rows[:, DEGREES] = np.degrees(rows[:, DEGREES])
        return {name: rows[:, i] for i, name in enumerate(TICK_FIELDS)}
