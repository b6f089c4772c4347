"""The walking controller: a reference pattern, the balance terms of thesis Table 5.1,
landing timing, odometry from foot placements, the stop decision and the stop itself.

Stages (thesis 5.4.2): stand on both feet -> walk (the pattern's amplitude ramps in over
``walk.blend_cycles`` periods; lift left, lower, lift right, lower ...) -> stop (a blend to
standing on both feet where they landed) -> still. Table 5.1's terms used here:

* landing timing: the swing leg should touch down at ``walk.touchdown_phase`` of its cycle;
  past that plus ``walk.landing_gate`` without a filtered touchdown, the pattern pauses (its
  velocity feed-forward zeroed) until the touchdown or ``walk.max_pause_s``;
* balance: torso-pitch P through both hips, and the ZMP compensator through the stance
  ankle(s), weighted by load share, on the low-pass-filtered measured ZMP;
* the swing-hip guard near the ball: a gait swing reaches ~0.3 m past its landing point and
  pulls back; when the coming swing could reach the ball, its hip is held at its landing angle.

The controller reads only encoders, the IMU (torso pitch, rate) and foot forces; simulator
truth feeds the records only.
"""

from __future__ import annotations

import math

import numpy as np

from biped_cli.config.walk import WalkConfig
from biped_cli.locomotion import kinematics as kin
from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.falls import fall_reason
from biped_cli.locomotion.records import STAGES, StrideRecord
from biped_cli.locomotion.sensing import OTHER, ContactFilter, Odometry
from biped_cli.sim.model import JOINT_NAMES, SIDES
from biped_cli.sim.walkworld import WalkWorld

PITCH_JOINTS = ("hip_pitch", "knee_pitch", "ankle_pitch")
STILL = {s: (0.0, 0.0, 0.0) for s in SIDES}


class WalkController:
    """Walks the robot of one ``WalkWorld`` until the stop decision, then stands still."""

    def __init__(self, world: WalkWorld, ref: Reference, cfg: WalkConfig,
                 target_toe_x: float | None, slip_m: float) -> None:
        self.w, self.ref, self.cfg = world, ref, cfg
        self.T, self.dt = ref.period_s, world.physics.time_step_s
        self.target = target_toe_x  # leading-toe x (m) the stop aims for; None: never stop
        self.contact = {s: ContactFilter(cfg.touchdown_force_n, cfg.touchdown_ticks) for s in SIDES}
        capped = cfg.odo_slip_capped_tables_m if cfg.trajectory == "tables" else (
            cfg.odo_slip_capped_gait_m)
        self.odo = Odometry(slip_m, world.geometry.ankle_to_toe_m, capped_slip_m=capped)
        self.stage, self.stage_t, self.phase = "stand", 0.0, 0.0
        self.step_index = 0  # next landing: even = left swing, odd = right swing
        self.pause_s = 0.0
        self.zmp_f: float | None = None
        self.hip_cap: float | None = None
        self.cmd = dict(STILL)
        self.stop_from = self.stop_pose = dict(STILL)
        self.strides = [StrideRecord(0, "left", cfg.stand_s)]
        self.rows: list[list[float]] = []
        self.fall: str | None = None
        self.max_steps: int | None = None

    # ---------------------------------------------------------------- pattern
    def swing(self) -> str:
        """The leg whose landing is awaited next."""
        return SIDES[self.step_index % 2]

    def gate(self) -> float:
        """Pattern phase (s) by which the awaited landing must have happened."""
        c = self.cfg
        return (c.touchdown_phase + c.landing_gate) * self.T + self.step_index * self.T / 2

    def amplitude(self) -> float:
        """Gait amplitude during the blend-in (0..1)."""
        return min(1.0, self.phase / (self.cfg.blend_cycles * self.T))

    def _pattern(self) -> tuple[dict, dict]:
        """URDF pitch targets (rad) and velocity feed-forward (rad/s) of both legs."""
        amp, pos, vel = self.amplitude(), {}, {}
        for side in SIDES:
            deg = {j: amp * v for j, v in self.ref.angles(side, self.phase).items()}
            pos[side] = kin.gait_to_urdf(deg)
            if self.hip_cap is not None and side == self.swing():
                pos[side] = (min(pos[side][0], self.hip_cap), *pos[side][1:])
            vel[side] = (0.0, 0.0, 0.0) if self.pause_s > 0 else kin.gait_rates_to_urdf(
                deg, self.ref.rates(side, self.phase), amp)
        return pos, vel

    def _balance(self, targets: dict, s: dict, hip_w: float, ankle_w: float) -> dict:
        """Table 5.1: torso-pitch P through both hips, ZMP compensator through the stance
        ankle(s) by load share."""
        c, loads = self.cfg, s["loads"]
        zmp = loads.zmp_x()
        if zmp is not None:
            a = self.dt / (c.zmp_filter_s + self.dt)
            self.zmp_f = zmp if self.zmp_f is None else self.zmp_f + a * (zmp - self.zmp_f)
        total = loads.force["left"] + loads.force["right"]
        hip_corr = -hip_w * c.pitch_p * s["pitch"]
        clip = math.radians(c.zmp_clip_deg)
        out = {}
        for side, (hip, knee, ankle) in targets.items():
            share = loads.force[side] / total if total > 1.0 else 0.0
            sole = loads.sole_centre_x(side)
            corr = 0.0
            if self.zmp_f is not None and sole is not None:
                corr = float(np.clip(-c.zmp_rad_per_m * (self.zmp_f - sole), -clip, clip))
            out[side] = (hip + hip_corr, knee, ankle + ankle_w * share * corr)
        return out

    # ---------------------------------------------------------------- events
    def fk_dx(self, s: dict, landed: str) -> float:
        """FK ankle-to-ankle x (m) of ``landed`` ahead of the other foot (encoders + IMU)."""
        g = self.w.geometry
        return (kin.ankle_x(g, s["pitch"], s["legs"][landed])
                - kin.ankle_x(g, s["pitch"], s["legs"][OTHER[landed]]))

    def _landed(self, landed: str, s: dict, t: float) -> None:
        """A step has landed: odometry, the stride's record, the stop decision, the guard."""
        dx = self.fk_dx(s, landed)
        rec = self.strides[-1]
        rec.end_s, rec.torso_x_m = t, float(s["pos"][0])
        rec.step_odo_m = self.odo.touchdown(landed, dx, self.hip_cap is not None)
        rec.step_m = self.w.ankle_x(landed) - self.w.ankle_x(OTHER[landed])
        foot = self.w.link_position(f"{landed}_foot")
        rec.foot_xy_m = (self.w.ankle_x(landed), float(foot[1]))
        if self.target is not None:
            rec.est_distance_m = self.target + self.cfg.aim_gap_m - self.odo.toe_x
        rec.true_distance_m = self._true_gap()
        self.step_index += 1
        self.pause_s, self.hip_cap = 0.0, None
        self.strides.append(StrideRecord(self.step_index, self.swing(), t))
        if self._should_stop():
            self.stage, self.stage_t = "stop", 0.0
            self.stop_from = dict(self.cmd)
            self.stop_pose = kin.split_stance(self.w.geometry, landed, dx)
        elif self._swing_reaches_ball():
            landing = self.ref.angles("left", self.cfg.touchdown_phase * self.T)
            self.hip_cap = kin.gait_to_urdf(landing)[0]

    def _true_gap(self) -> float:
        ball = self.w.ball_position()
        if ball is None:
            return float("nan")
        return float(ball[0] - self.ball_radius_m - self.w.leading_toe_x())

    ball_radius_m = 0.11

    def _should_stop(self) -> bool:
        """Stop here if the gap after stopping now is nearer the band centre than after one
        more typical step (odometry estimate plus the calibrated stop carry)."""
        if self.max_steps is not None and self.step_index >= self.max_steps:
            return True
        if self.target is None or self.amplitude() < 1.0:
            return False
        now = self.odo.toe_x + self.cfg.stop_carry_m
        nxt = self.odo.typical_step(self.cfg.default_step_m)
        return abs(now - self.target) <= abs(now + nxt - self.target)

    def _swing_reaches_ball(self) -> bool:
        if self.target is None:
            return False
        reach = self.odo.toe_x + self.odo.typical_step(self.cfg.default_step_m)
        return reach + self.cfg.swing_overshoot_m > self.target + self.cfg.aim_gap_m

    # ---------------------------------------------------------------- the loop
    def sense(self) -> dict:
        """Encoders, IMU and foot forces of this instant (plus the torso position, records)."""
        q = self.w.joint_angles_rad()
        pitch, rate = self.w.torso_pitch()
        legs = {s: tuple(q[f"{s}_{j}"] for j in PITCH_JOINTS) for s in SIDES}
        pos = self.w.torso_pose()[0]
        return {"q": q, "legs": legs, "pitch": pitch, "rate": rate, "loads": self.w.foot_loads(),
                "pos": pos}

    def tick(self) -> bool:
        """One control step and one physics step; False when the walk is over."""
        c, t, s = self.cfg, self.w.sim_time_s, self.sense()
        events = {side: self.contact[side].update(s["loads"].force[side]) for side in SIDES}
        vel = None
        if self.stage == "stand":
            targets = dict(STILL)
            if self.stage_t >= c.stand_s:
                self.stage, self.stage_t = "walk", 0.0
        elif self.stage == "walk":
            targets, vel = self._walk_tick(events, s, t)
            amp = self.amplitude()
            targets = self._balance(targets, s, amp, amp)
        elif self.stage == "stop":
            b = kin.smoothstep(self.stage_t / c.stop_s)
            blend = {side: tuple((1 - b) * a + b * z for a, z in zip(self.stop_from[side],
                                                                   self.stop_pose[side]))
                     for side in SIDES}
            targets = self._balance(blend, s, 1.0, 1.0 - min(1.0, self.stage_t / c.stop_s))
            if self.stage_t >= c.stop_s:
                self.stage, self.stage_t = "still", 0.0
        else:
            targets = self._balance(dict(self.stop_pose), s, 1.0, 0.0)
            if (self.stage_t > 0.2 and self.w.torso_speed() < c.settle_speed_mps) or (
                    self.stage_t >= c.settle_max_s):
                return False
        self.cmd = targets
        self._command(targets, vel)
        self.w.step()
        self.stage_t += self.dt
        self._record(t, s)
        self.fall = fall_reason(s["loads"].other_link, float(s["pos"][2]), s["pitch"],
                                c.fall_min_torso_z_m, c.fall_max_pitch_deg)
        if self.fall is not None:
            self.strides[-1].fell, self.strides[-1].end_s = True, t
            return False
        return not (self.stage == "walk" and t > c.max_walk_s)

    def pose_tick(self, targets: dict, stage: str) -> bool:
        """One step holding ``targets`` (URDF, per side) with the balance terms, as ``stage``
        (the kick's); False on a fall."""
        s = self.sense()
        self.stage = stage
        self.cmd = self._balance(targets, s, 1.0, 1.0)
        self._command(self.cmd, None)
        self.w.step()
        self._record(self.w.sim_time_s, s)
        self.fall = fall_reason(s["loads"].other_link, float(s["pos"][2]), s["pitch"],
                                self.cfg.fall_min_torso_z_m, self.cfg.fall_max_pitch_deg)
        return self.fall is None

    def _walk_tick(self, events: dict, s: dict, t: float) -> tuple[dict, dict | None]:
        """Landing timing and the pattern's phase; the pattern's targets."""
        swing, ramping = self.swing(), self.amplitude() < 1.0
        expected = self.phase > self.gate() - self.cfg.landing_window * self.T
        if events[swing] and expected and not ramping:
            self._landed(swing, s, t)
            if self.stage != "walk":
                return dict(self.cmd), None
        nxt = self.phase + self.dt
        if nxt <= self.gate():
            self.phase = nxt
        elif ramping or self.pause_s >= self.cfg.max_pause_s:
            # blend-in steps are tiny, and a pause has timed out: count the step by phase
            self._landed(swing, s, t)
            if self.stage != "walk":
                return dict(self.cmd), None
            self.phase = nxt
        else:
            self.pause_s += self.dt
        return self._pattern()

    def _command(self, targets: dict, vel: dict | None) -> None:
        pos = {n: 0.0 for n in JOINT_NAMES}
        rate = {}
        for side, trio in targets.items():
            for k, j in enumerate(PITCH_JOINTS):
                pos[f"{side}_{j}"] = trio[k]
                rate[f"{side}_{j}"] = 0.0 if vel is None else vel[side][k]
        self.w.drive(pos, rate)

    def _ball_xy(self) -> tuple[float, float]:
        """Simulation truth for the records: the ball's centre (m), nan without a ball."""
        ball = self.w.ball_position()
        return (float("nan"),) * 2 if ball is None else (float(ball[0]), float(ball[1]))

    def _record(self, t: float, s: dict) -> None:
        loads, rec = s["loads"], self.strides[-1]
        zmp, margin = loads.zmp_x(), loads.zmp_margin()
        pitch_deg = math.degrees(s["pitch"])
        if self.stage == "walk" and zmp is not None:
            rec.min_zmp_margin_m = min(rec.min_zmp_margin_m, margin)
            rec.max_pitch_deg = max(rec.max_pitch_deg, abs(pitch_deg))
        cmd = {n: 0.0 for n in JOINT_NAMES}
        for side, trio in self.cmd.items():
            cmd.update({f"{side}_{j}": trio[k] for k, j in enumerate(PITCH_JOINTS)})
        self.rows.append(
            [t, self.phase, STAGES[self.stage], s["pos"][0], s["pos"][2], pitch_deg,
             float("nan") if zmp is None else zmp, margin, loads.force["left"],
             loads.force["right"], float(self.contact["left"].loaded),
             float(self.contact["right"].loaded), *self._ball_xy()]
            + [math.degrees(cmd[n]) for n in JOINT_NAMES]
            + [math.degrees(s["q"][n]) for n in JOINT_NAMES]
        )
