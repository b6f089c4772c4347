"""The free walker: a 12-DOF biped that balances itself and turns (beyond the thesis).

Sensor readings in, joint targets out (``FreeWalker.command``), one control period at a time:

1. **Footsteps** toward the target pose (``footsteps.plan``), re-planned at every touchdown
   from where the robot estimates its feet are (odometry of the feet, ``freesense``).
2. **Pattern**: a LIPM ZMP preview controller (``lipm``) moves the planned CoM so that its
   ZMP follows the footsteps 1.6 s ahead.
3. **Re-planning from the measured state** at every step: at touchdown the pattern's CoM state
   moves toward the estimated one (``free.replan_blend``); at lift-off the capture-point error
   (estimated DCM less the pattern's), grown to touchdown, moves where the swing foot lands
   (``free.step_adjust_gain``), and the ZMP reference is rebuilt with it.
4. **CoM servo** (position and velocity terms) and **ankle levelling** of the stance feet.
5. **Closed-form leg IK** (``legik``) puts the pelvis where the body model says the CoM comes
   out right (``bodymodel``, at the commanded angles) and the feet flat where planned.

Thesis Table 5.1's jobs here: its ZMP compensator is the preview pattern plus the step
adjustment; its torso-pitch and damping terms are the CoM servo's position and velocity
terms; its landing timing is the fixed step timeline, re-planned at each touchdown.
"""

# size: one controller's state machine (stand, walk, settle) and its per-tick command

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config.freewalk import FreeWalkConfig
from biped_cli.locomotion import footsteps as fs
from biped_cli.locomotion.bodymodel import BodyModel
from biped_cli.locomotion.freesense import Estimator, Reading
from biped_cli.locomotion.legik import leg_ik, rot_z, to_urdf
from biped_cli.locomotion.lipm import PreviewAxis, omega, preview_gains
from biped_cli.locomotion.protocol import Targets

PLAN_STEPS = 8  # landings planned ahead (the preview needs about three)
ADJUST_UNTIL = 0.8  # the landing may move until this fraction of the swing
MIN_WIDTH_M = 0.15  # an adjusted landing stays this far beside the stance ankle
ADJUST_STEP_M = 0.002  # the landing (and the ZMP reference) move only by more than this
ADJUST_EVERY = 4  # the adjustment is recomputed every this many control periods
ADJUST_FILTER = 0.5  # low-pass weight of a new adjustment
HORIZON_S = 8.0  # length of the ZMP reference built at each touchdown (s)


@dataclass
class StepEvent:
    """A touchdown: which foot, where the robot believes it landed, and when."""

    side: str
    t_s: float
    estimate: fs.Footstep
    planned: fs.Footstep
    adjusted_m: float  # how far the capture-point adjustment moved the landing (m)


def walking_heights(body: BodyModel, cfg: FreeWalkConfig, ankle_h_m: float
                    ) -> tuple[float, float]:
    """The torso origin's height while walking, and the pendulum's CoM height (m)."""
    torso_z = ankle_h_m + cfg.hip_height_m - float(body.layout.hip_offset_m["left"][2])
    return torso_z, torso_z + float(body.com({s: (0.0,) * 6 for s in ("left", "right")})[2])


class FreeWalker:
    """The controller of one free walk; ``command`` once per physics step."""

    def __init__(self, body: BodyModel, est: Estimator, cfg: FreeWalkConfig, dt_s: float,
                 torso_z0_m: float, thigh_m: float, shank_m: float) -> None:
        self.body, self.est, self.cfg, self.dt = body, est, cfg, dt_s
        est.attitude_tau_s = cfg.attitude_tau_s
        self.legs_len = (thigh_m, shank_m)
        self.torso_z0 = torso_z0_m
        self.torso_z, self.zc = walking_heights(body, cfg, est.ankle_h)
        gains = preview_gains(dt_s, self.zc, cfg.preview_s)
        self.n_ref = len(gains.gd) + 1
        self.omega = omega(self.zc)
        self.axes: list[PreviewAxis] | None = None
        self._gains = gains
        self.lim = fs.StepLimits(cfg.max_step_m, cfg.max_back_m, cfg.max_side_m,
                                 math.radians(cfg.max_turn_deg), cfg.stance_width_m)
        self.timing = fs.StepTiming(cfg.double_support_s, cfg.single_support_s)
        self.stage, self.t = "stand", 0.0
        self.support, self.swing = "right", "left"
        self.target: tuple[float, float, float] | None = None
        self.landings: list[fs.Footstep] = []
        self.swing_from: fs.Footstep | None = None
        self.ref = np.zeros((1, 2))
        self.ref_start = np.zeros(2)
        self.k_ref = 0
        self.t_step = 0.0
        self.adjusted = 0.0
        self.nominal: fs.Footstep | None = None
        self.delta = np.zeros(2)
        self.ticks = 0
        self.first = True
        self.legs_cmd = {s: (0.0,) * 6 for s in ("left", "right")}
        self.events: list[StepEvent] = []
        self.landed_now: str | None = None
        self.settle_t = 0.0
        self.c_pattern = np.zeros(2)
        self.servo_from = None  # when the CoM servo began to ramp in (s)
        self.last_command: dict[str, float] = {}
        self.zmp_ref_now = np.zeros(2)

    # ------------------------------------------------------------------ plan
    def set_target(self, pose: tuple[float, float, float]) -> None:
        """Walk the walking frame (the feet's midpoint and heading) to ``pose``; takes effect
        at the next touchdown (immediately while standing or settled)."""
        self.target = tuple(float(v) for v in pose)
        if self.stage == "settle":  # from standing: the CoM shifts over slowly, as at first
            self.stage, self.settle_t, self.first = "walk", 0.0, True
            self._replan(first=True)

    @property
    def done(self) -> bool:
        """At the target, feet side by side, settled."""
        return self.stage == "settle" and self.settle_t >= self.cfg.settle_s

    def _supports(self) -> list[fs.Footstep]:
        """The feet the ZMP moves over: none when there is nowhere to step (it goes to the
        feet's midpoint)."""
        return [self.est.feet[self.support]] + self.landings if self.landings else []

    def _build_ref(self, first_double_s: float | None = None) -> None:
        """The ZMP reference from now (``footsteps.ends``: a closed plan rests between the
        feet; with nowhere to step, it goes to the feet's midpoint)."""
        ahead = self.cfg.zmp_ahead_m
        sup, mid = fs.ends(self._supports(), self.cfg.stance_width_m, ahead)
        if not sup:
            mid = fs.stand_point(self.est.feet["left"], self.est.feet["right"], ahead)
        self.ref = fs.zmp_reference(self.ref_start, sup, self.timing, self.dt, HORIZON_S,
                                    ahead, mid, first_double_s)

    def _replan(self, first: bool) -> None:
        """New footsteps from the estimated stance foot; a new ZMP reference from now."""
        self.landings = [] if self.target is None else fs.plan(
            self.est.feet[self.support], self.target, self.lim, PLAN_STEPS,
            other=self.est.feet[self.swing])
        self.swing_from = self.est.feet[self.swing]
        self.ref_start = self.zmp_ref_now.copy()
        self.k_ref = 0
        ds = self.cfg.first_shift_s if first else None
        self.t_step = (self.cfg.double_support_s - ds) if first else 0.0
        self._build_ref(ds)
        if not self.landings:
            self.stage = "settle"

    # --------------------------------------------------------------- command
    def command(self, r: Reading) -> Targets:
        """Joint targets (rad, by URDF name) for this control period (``protocol.Controller``)."""
        self.landed_now = None
        self.est.update(r, self.support)
        if self.axes is None:
            c = self.est.com
            self.axes = [PreviewAxis(self._gains, float(v)) for v in c[:2]]
            self.zmp_ref_now = c[:2].copy()
        if self.stage == "stand":
            a = min(1.0, self.t / self.cfg.stand_s)
            tz = self.torso_z0 + (self.torso_z - self.torso_z0) * (3 * a * a - 2 * a**3)
            if self.t >= self.cfg.stand_s and self.target is not None:
                self.stage, self.servo_from = "walk", self.t
                self._replan(first=True)
            c_cmd = np.array([self.axes[0].position, self.axes[1].position])
            feet = self._feet_now()
        else:
            tz = self.torso_z
            c_cmd = self._pattern_tick()
            feet = self._feet_now()
            if self.stage == "walk":
                self._advance(r)
            else:
                self.settle_t += self.dt
        self.t += self.dt
        self.last_command = self._joints(r, c_cmd, tz, feet)
        return Targets(self.last_command)

    def _pattern_tick(self) -> np.ndarray:
        c = self.cfg
        k = self.k_ref
        sl = self.ref[k:k + self.n_ref]
        if len(sl) < self.n_ref:
            sl = np.vstack([sl, np.repeat(sl[-1:], self.n_ref - len(sl), 0)])
        self.zmp_ref_now = sl[0].copy()
        for i, ax in enumerate(self.axes):
            ax.step(sl[:, i])
        self.k_ref += 1
        pat = np.array([ax.position for ax in self.axes])
        vel = np.array([ax.velocity for ax in self.axes])
        self.c_pattern = pat
        # the servo ramps in over the first shift: switched on at once, the CoM that moved
        # while the robot lowered itself became a jump of the command (a hop of 2.5 cm)
        a = min(1.0, (self.t - self.servo_from) / c.first_shift_s)
        k = a * a * (3.0 - 2.0 * a)
        return pat + k * (c.com_p * (pat - self.est.com[:2]) + c.com_d * (vel - self.est.vel[:2]))

    def _advance(self, r: Reading) -> None:
        """The step timeline: the swing's capture-point adjustment, touchdown (re-plan)."""
        c = self.cfg
        before = self.t_step
        self.t_step += self.dt
        if before < c.double_support_s <= self.t_step and self.landings:
            self.nominal, self.delta = self.landings[0], np.zeros(2)
        swing_s = (self.t_step - c.double_support_s) / c.single_support_s
        self.ticks += 1
        if 0.0 <= swing_s < ADJUST_UNTIL and self.landings and self.ticks % ADJUST_EVERY == 0:
            self._adjust_landing(c.single_support_s * (1.0 - swing_s))
        if self.t_step >= self.timing.step_s - 1e-9 and self.landings:
            planned = self.landings[0]
            landed = self.est.landed(r, self.swing)
            self.events.append(StepEvent(self.swing, r.t_s, landed, planned, self.adjusted))
            self.landed_now = self.swing
            self.support, self.swing = self.swing, self.support
            self._blend_pattern()
            self.adjusted = 0.0
            self._replan(first=False)

    def _adjust_landing(self, remaining_s: float) -> None:
        """Capture-point step adjustment during the swing: the estimated DCM's lead over the
        pattern's, grown to touchdown, moves the landing (never across the stance foot)."""
        c = self.cfg
        if c.step_adjust_gain <= 0:
            return
        pat = np.array([[ax.position, ax.velocity] for ax in self.axes])
        xi_pat = pat[:, 0] + pat[:, 1] / self.omega
        xi_est = self.est.com[:2] + self.est.vel[:2] / self.omega
        err = xi_est - xi_pat
        size = float(np.linalg.norm(err))
        # a dead band: the estimate trails the pattern a little at every step, which is no
        # push to catch (without it the steps shorten and the walk slows)
        err = err * max(0.0, size - c.adjust_deadband_m) / size if size > 0 else err
        raw = c.step_adjust_gain * math.exp(self.omega * remaining_s) * err
        self.delta = self.delta + ADJUST_FILTER * (raw - self.delta)  # the estimate is noisy
        delta = self.delta.copy()
        norm = float(np.linalg.norm(delta))
        if norm > c.max_adjust_m:
            delta *= c.max_adjust_m / norm
        land = fs.keep_apart(self.est.feet[self.support], fs.Footstep(
            self.nominal.side, self.nominal.x + float(delta[0]),
            self.nominal.y + float(delta[1]), self.nominal.yaw), MIN_WIDTH_M)
        if abs(land.x - self.landings[0].x) + abs(land.y - self.landings[0].y) < ADJUST_STEP_M:
            return
        rest = [] if self.target is None else fs.plan(land, self.target, self.lim,
                                                      PLAN_STEPS - 1)
        self.landings = [land] + rest
        self.adjusted = math.hypot(land.x - self.nominal.x, land.y - self.nominal.y)
        k = self.k_ref
        self._build_ref(self.cfg.first_shift_s if self.first else None)
        self.k_ref = k

    def _blend_pattern(self) -> None:
        b = self.cfg.replan_blend
        self.first = False
        for i, ax in enumerate(self.axes):
            ax.shift(b * (float(self.est.com[i]) - ax.position),
                     b * (float(self.est.vel[i]) - ax.velocity))

    def _feet_now(self) -> dict[str, tuple[np.ndarray, float]]:
        """Each foot's commanded ankle point (x, y, lift) and heading now."""
        f = self.est.feet
        out = {s: (np.array([f[s].x, f[s].y, 0.0]), f[s].yaw) for s in f}
        c = self.cfg
        if self.stage == "walk" and self.landings and self.t_step > c.double_support_s:
            s = (self.t_step - c.double_support_s) / c.single_support_s
            out[self.swing] = fs.swing_pose(self.swing_from, self.landings[0], s, c.step_height_m)
        return out

    def _joints(self, r: Reading, c_cmd: np.ndarray, tz: float, feet) -> dict[str, float]:
        """Pelvis from the commanded CoM through the body model; both legs by IK."""
        yaws = [feet[s][1] for s in feet]
        yaw = math.atan2(sum(math.sin(y) for y in yaws), sum(math.cos(y) for y in yaws))
        torso_r = rot_z(yaw)
        off = torso_r @ self.body.com(self.legs_cmd)
        torso = np.array([c_cmd[0] - off[0], c_cmd[1] - off[1], tz])
        q, legs = {}, {}
        g = self.cfg.ankle_level_gain
        for side, (p, fyaw) in feet.items():
            hip = torso + torso_r @ self.body.layout.hip_offset_m[side]
            ankle = np.array([p[0], p[1], self.est.ankle_h + p[2]])
            a = leg_ik(hip, torso_r, ankle, rot_z(fyaw), *self.legs_len)
            legs[side] = a
            if g > 0 and p[2] == 0.0:
                roll, pitch = self.est.foot_tilt(r, side)
                a = (*a[:4], a[4] - g * pitch, a[5] - g * roll)
            q.update(to_urdf(side, a))
        self.legs_cmd = legs
        return q
