"""The thesis walking controller: a reference pattern, the balance terms of thesis Table 5.1,
landing timing, odometry from foot placements, and the stop itself.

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

It is a ``protocol.Controller``: it reads only ``sensing.Readings`` (encoders, the IMU's torso
pitch and rate, foot forces) and returns ``protocol.Targets``; it never sees the world. Where
to stop is the task's decision (``locomotion.task``), asked at every landing through
``should_stop``; the task also records, tests for falls and re-aims after each look.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from biped_cli.config.walk import WalkConfig
from biped_cli.locomotion import kinematics as kin
from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.kinematics import ANKLE, HIP, KNEE
from biped_cli.locomotion.protocol import Targets
from biped_cli.locomotion.sensing import OTHER, ContactFilter, Odometry, Readings
from biped_cli.sim.model import PITCH_JOINTS, SIDES
from biped_cli.sim.walkworld import LegGeometry

STILL = {s: kin.leg(0.0, 0.0, 0.0) for s in SIDES}


@dataclass(frozen=True)
class Touchdown:
    """A landing the controller registered: ``leg`` touched down at ``t_s``, ``dx_m`` ahead of
    the other ankle by leg FK, a step of ``step_odo_m`` by odometry; ``next_leg`` swings now."""

    leg: str
    t_s: float
    dx_m: float
    step_odo_m: float
    index: int  # landings so far
    next_leg: str


@dataclass(frozen=True)
class Progress:
    """What the stop decision may know at a landing: the robot's own estimates only."""

    steps: int  # landings so far
    ramped: bool  # the gait's blend-in is over
    toe_x_m: float  # odometry: the leading toe's x
    typical_step_m: float  # odometry: the leading ankle's typical advance per step
    aim_toe_x_m: float | None  # where the leading toe should stop (None: no ball)


class WalkController:
    """The thesis gait/tables controller: walks until the task says stop, then stands still."""

    def __init__(self, ref: Reference, cfg: WalkConfig, geometry: LegGeometry, dt_s: float,
                 slip_m: float, should_stop: Callable[[Progress], bool]) -> None:
        self.ref, self.cfg, self.geo = ref, cfg, geometry
        self.T, self.dt = ref.period_s, dt_s
        self.should_stop = should_stop
        self.target: float | None = None  # leading-toe x (m) the stop aims for (``aim``)
        self.contact = {s: ContactFilter(cfg.touchdown_force_n, cfg.touchdown_ticks) for s in SIDES}
        capped = cfg.odo_slip_capped_m.of(cfg.trajectory)
        self.odo = Odometry(slip_m, geometry.ankle_to_toe_m, capped_slip_m=capped)
        self.stage, self.stage_t, self.phase = "stand", 0.0, 0.0
        self.step_index = 0  # next landing: even = left swing, odd = right swing
        self.pause_s = 0.0
        self.zmp_f: float | None = None
        self.hip_cap: float | None = None
        self.cmd = dict(STILL)
        self.stop_from = self.stop_pose = dict(STILL)
        self.landed_now: str | None = None
        self.touchdown: Touchdown | None = None  # the latest landing

    # ---------------------------------------------------------------- the protocol
    def aim(self, toe_x_m: float | None) -> None:
        """Where the leading toe should stop (odometry frame, m); None: never stop."""
        self.target = toe_x_m

    @property
    def done(self) -> bool:
        """True once standing still after the stop."""
        return self.stage == "still"

    @property
    def still_s(self) -> float | None:
        """How long it has stood still (s), or None before."""
        return self.stage_t if self.stage == "still" else None

    def command(self, r: Readings) -> Targets:
        """One control period: landing timing, the pattern, the stop, the balance terms."""
        c = self.cfg
        self.landed_now = None
        events = {side: self.contact[side].update(r.loads.force[side]) for side in SIDES}
        vel = None
        if self.stage == "stand":
            targets = dict(STILL)
            if self.stage_t >= c.stand_s:
                self.stage, self.stage_t = "walk", 0.0
        elif self.stage == "walk":
            targets, vel = self._walk_tick(events, r, r.t_s)
            amp = self.amplitude()
            targets = self._balance(targets, r, amp, amp)
        elif self.stage == "stop":
            b = kin.smoothstep(self.stage_t / c.stop_s)
            blend = {side: {j: (1 - b) * self.stop_from[side][j] + b * self.stop_pose[side][j]
                            for j in PITCH_JOINTS} for side in SIDES}
            targets = self._balance(blend, r, 1.0, 1.0 - min(1.0, self.stage_t / c.stop_s))
            if self.stage_t >= c.stop_s:
                self.stage, self.stage_t = "still", 0.0
        else:
            targets = self._balance(dict(self.stop_pose), r, 1.0, 0.0)
        self.cmd = targets
        self.stage_t += self.dt
        return self._targets(targets, vel)

    def hold(self, r: Readings, pose: dict[str, kin.Leg], stage: str) -> Targets:
        """Hold ``pose`` (URDF, per side) with the balance terms, as ``stage`` (the kick's)."""
        self.stage = stage
        self.cmd = self._balance(pose, r, 1.0, 1.0)
        return self._targets(self.cmd, None)

    def stance(self, r: Readings) -> tuple[str, float]:
        """The leading leg (the last to land) and its FK lead over the other ankle (m)."""
        leading = self.touchdown.leg if self.touchdown is not None else "left"
        return leading, self.fk_dx(r, leading)

    def _targets(self, legs: dict[str, kin.Leg], vel: dict | None) -> Targets:
        angles, rates = {}, {}
        for side, pose in legs.items():
            for j in PITCH_JOINTS:
                angles[f"{side}_{j}"] = pose[j]
                rates[f"{side}_{j}"] = 0.0 if vel is None else vel[side][j]
        return Targets(angles, rates)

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
            angles, rates = self.ref.angles_rates(side, self.phase)
            deg = {j: amp * v for j, v in angles.items()}
            pos[side] = kin.gait_to_urdf(deg)
            if self.hip_cap is not None and side == self.swing():
                pos[side][HIP] = min(pos[side][HIP], self.hip_cap)
            vel[side] = STILL[side] if self.pause_s > 0 else kin.gait_rates_to_urdf(
                deg, rates, amp)
        return pos, vel

    def _balance(self, targets: dict, r: Readings, hip_w: float, ankle_w: float) -> dict:
        """Table 5.1: torso-pitch P through both hips, ZMP compensator through the stance
        ankle(s) by load share. Not ``envs.physics.Balance`` (the one-leg learning stance, on
        the simulator's CoM): this walks on the sensors' readings alone."""
        c, loads = self.cfg, r.loads
        zmp = loads.zmp_x()
        if zmp is not None:
            a = self.dt / (c.zmp_filter_s + self.dt)
            self.zmp_f = zmp if self.zmp_f is None else self.zmp_f + a * (zmp - self.zmp_f)
        total = loads.force["left"] + loads.force["right"]
        hip_corr = -hip_w * c.pitch_p * r.pitch
        clip = math.radians(c.zmp_clip_deg)
        out = {}
        for side, pose in targets.items():
            share = loads.force[side] / total if total > 1.0 else 0.0
            sole = loads.sole_centre_x(side)
            corr = 0.0
            if self.zmp_f is not None and sole is not None:
                corr = min(max(-c.zmp_rad_per_m * (self.zmp_f - sole), -clip), clip)
            out[side] = kin.leg(pose[HIP] + hip_corr, pose[KNEE],
                                pose[ANKLE] + ankle_w * share * corr)
        return out

    # ---------------------------------------------------------------- events
    def fk_dx(self, r: Readings, landed: str) -> float:
        """FK ankle-to-ankle x (m) of ``landed`` ahead of the other foot (encoders + IMU)."""
        g = self.geo
        return (kin.ankle_x(g, r.pitch, r.leg(landed, PITCH_JOINTS))
                - kin.ankle_x(g, r.pitch, r.leg(OTHER[landed], PITCH_JOINTS)))

    def progress(self) -> Progress:
        """The robot's estimate of where it is, for the stop decision."""
        return Progress(self.step_index, self.amplitude() >= 1.0, self.odo.toe_x,
                        self.odo.typical_step(self.cfg.default_step_m), self.target)

    def _landed(self, landed: str, r: Readings, t: float) -> None:
        """A step has landed: odometry, the task's stop decision, the swing guard."""
        dx = self.fk_dx(r, landed)
        step = self.odo.touchdown(landed, dx, self.hip_cap is not None)
        self.step_index += 1
        self.pause_s, self.hip_cap = 0.0, None
        self.landed_now = landed
        self.touchdown = Touchdown(landed, t, dx, step, self.step_index, self.swing())
        if self.should_stop(self.progress()):
            self.stage, self.stage_t = "stop", 0.0
            self.stop_from = dict(self.cmd)
            self.stop_pose = kin.split_stance(self.geo, landed, dx)
        elif self._swing_reaches_ball():
            landing = self.ref.angles("left", self.cfg.touchdown_phase * self.T)
            self.hip_cap = kin.gait_to_urdf(landing)[HIP]

    def _swing_reaches_ball(self) -> bool:
        if self.target is None:
            return False
        reach = self.odo.toe_x + self.odo.typical_step(self.cfg.default_step_m)
        return reach + self.cfg.swing_overshoot_m > self.target + self.cfg.aim_gap_m

    def _walk_tick(self, events: dict, r: Readings, t: float) -> tuple[dict, dict | None]:
        """Landing timing and the pattern's phase; the pattern's targets."""
        swing, ramping = self.swing(), self.amplitude() < 1.0
        expected = self.phase > self.gate() - self.cfg.landing_window * self.T
        if events[swing] and expected and not ramping:
            self._landed(swing, r, t)
            if self.stage != "walk":
                return dict(self.cmd), None
        nxt = self.phase + self.dt
        if nxt <= self.gate():
            self.phase = nxt
        elif ramping or self.pause_s >= self.cfg.max_pause_s:
            # blend-in steps are tiny, and a pause has timed out: count the step by phase
            self._landed(swing, r, t)
            if self.stage != "walk":
                return dict(self.cmd), None
            self.phase = nxt
        else:
            self.pause_s += self.dt
        return self._pattern()
