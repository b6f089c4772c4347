"""The PyBullet backend of the joint environment: physics decides where the joint gets.

The robot stands on its support leg (the other leg from the learning joint's); the learning
leg is lifted and its joint is driven along the thesis grid by position control. Balance
follows thesis Table 5.1 on the support ankle: a ZMP compensator that moves the pelvis fore
and aft over the sole, and damping of the torso's pitch rate (plus App. D's joint damping).
The legs have no ankle roll, so a guide holds the frontal plane (urdf/README.md). After every
move the robot must have its ZMP inside the support polygon, its torso upright and at height;
otherwise the move is reported as a fall and the robot is put back where it last stood stably.
"""

from __future__ import annotations

import math

import numpy as np

from biped_cli.config.grid import grid_deg
from biped_cli.config.physics import PhysicsConfig
from biped_cli.envs.base import JointEnv, Move
from biped_cli.envs.picture import HEIGHT, WIDTH
from biped_cli.errors import ConfigError, ModelError
from biped_cli.sim.model import other_side
from biped_cli.sim.simulator import Simulator
from biped_cli.sim.stability import is_stable, sagittal_margin

#: Most snapshots remembered per environment (start states and transitions; one is about
#: 170 kB). With steps of 0 or +1 a run needs about one per grid state; beyond the cap each
#: new state is saved, used and freed.
MAX_KEPT_STATES = 256
PICTURE_SIZE = (WIDTH, HEIGHT)  # render(): the same size as the grid backend's picture
#: Kinematic balancing step: about one over the CoM height, a full correction per iteration.
_FULL_GAIN_RAD_PER_M = 1.2


class Balance:
    """The support leg's balance controller of thesis Table 5.1, acting on its ankle pitch.

    ZMP compensator: integrates the CoM's forward error over the support sole into the ankle
    target, so the pelvis moves fore and aft to hold the ZMP (5.16). Damping: subtracts a
    term proportional to the torso's pitch rate, which kills the rocking of the body on the
    foot (5.15, u_c = u - k_d * theta_dot).

    Not the walk's ``WalkController._balance``: this one holds a one-leg learning stance from
    the simulator's CoM through one ankle; that one walks on the sensors' measured ZMP and
    torso pitch through hips and ankles by load share (``walk.*`` gains, not ``physics.*``).
    """

    def __init__(self, sim: Simulator, support: str, physics: PhysicsConfig) -> None:
        self.sim = sim
        self.support = support
        self.ankle = f"{support}_ankle_pitch"
        self.limits = sim.joint_limits_deg(self.ankle)
        self.gain_rad_per_m = physics.zmp_gain_sagittal_rad_per_m
        self.damping_s = physics.ankle_damping_s
        self.base_deg = 0.0

    def _compensated(self, gain_rad_per_m: float) -> float:
        err_x = self.sim.center_of_mass()[0] - self.sim.sole_center(self.support)[0]
        deg = self.base_deg - math.degrees(gain_rad_per_m * err_x)
        return float(np.clip(deg, *self.limits))

    def update(self) -> None:
        """One controller update of the support-ankle target."""
        self.base_deg = self._compensated(self.gain_rad_per_m)
        pitch_rate = self.sim.torso_velocity()[1][1]
        damped = self.base_deg - math.degrees(self.damping_s * pitch_rate)
        self.sim.set_targets({self.ankle: float(np.clip(damped, *self.limits))})

    def balance_pose(self, pose: dict[str, float], foot_xy: tuple[float, float]) -> None:
        """Place the robot in `pose` with the CoM statically over the support sole.

        Construction only (teleports): iterates the compensator on the kinematics, so the
        one-leg stance starts balanced instead of tipping off the sole's edge.
        """
        pose = dict(pose)
        self.base_deg = pose[self.ankle]
        for _ in range(20):
            self.sim.place(pose, f"{self.support}_foot", foot_xy)
            self.base_deg = pose[self.ankle] = self._compensated(_FULL_GAIN_RAD_PER_M)
        self.sim.place(pose, f"{self.support}_foot", foot_xy)


class PyBulletJointEnv(JointEnv):
    """One learning joint of the PyBullet biped, balanced on the other leg."""

    def __init__(
        self,
        config,
        joint: str,
        fixed_deg: dict[str, float] | None = None,
        leg: str | None = None,
    ) -> None:
        j = config.joints[joint]
        super().__init__(
            grid_deg(j.start_deg, j.goal_deg, j.states),
            config.task.actions,
            config.task.stay_limit,
            config.reward_rate,
        )
        self.physics: PhysicsConfig = config.physics
        self._tilt = 0.0
        self.sim = Simulator(self.physics)
        try:
            self._setup(config, joint, fixed_deg or {}, leg)
        except Exception:
            self.sim.close()
            raise

    def _setup(self, config, joint: str, fixed_deg: dict[str, float], leg: str | None) -> None:
        ph, sim = self.physics, self.sim
        self.joint_name = config.urdf_joint(joint, leg)
        sim.joint_index(self.joint_name)
        lo, hi = sim.joint_limits_deg(self.joint_name)
        if self.grid_deg.min() < lo - 1e-3 or self.grid_deg.max() > hi + 1e-3:
            raise ModelError(
                f"{self.joint_name} grid {self.grid_deg[0]:g}..{self.grid_deg[-1]:g} deg lies "
                f"outside its URDF limits {lo:.1f}..{hi:.1f} deg"
            )
        swing = self.joint_name.split("_", 1)[0]
        support = ph.support_leg
        if support == "auto":
            support = other_side(swing)
        if support == swing:
            raise ConfigError(
                f"physics.support_leg {support!r} cannot carry the robot while its own "
                f"{self.joint_name} learns"
            )
        fixed = {}
        for name, deg in fixed_deg.items():
            full = config.urdf_joint(name, leg) if name in config.joints else name
            sim.joint_index(full)
            fixed[full] = float(deg)
        pose = {**ph.support_deg.by_joint(support), **ph.swing_deg.by_joint(swing), **fixed}
        pose[self.joint_name] = float(self.grid_deg[0])
        self.support = support
        self.balance = Balance(sim, support, ph)
        self.balance.balance_pose(pose, (0.0, 0.0))
        if ph.sagittal_guide:
            sim.add_sagittal_guide()
        self._settle(ph.stance_settle_s)
        ok, extras = self._judge(self.grid_deg[0])
        if not ok:
            raise ModelError(
                f"the one-leg stance for {self.joint_name} is not stable "
                f"(ZMP margin {extras['margin_m']:.3f} m, torso tilt {self._tilt:.1f} deg)"
            )
        self._balance_deg: dict[int, float] = {}
        self._starts: dict[int, int] = {0: self._save()}
        self._children: dict[tuple[int, int], int] = {}
        self._kept: set[int] = {self._starts[0]}
        self._last = self._starts[0]

    # ------------------------------------------------------------------ physics
    def _settle(self, max_s: float) -> None:
        """Step until every joint is slower than the threshold (or max_s, or a fall)."""
        ph, sim = self.physics, self.sim
        k = ph.settle_check_steps
        chunks = max(1, math.ceil(max_s / (k * ph.time_step_s)))
        for i in range(chunks):
            sim.step(k)
            self.balance.update()
            if i >= 1 and self._still():
                return
            (_, _, height), tilt = sim.torso_pose()
            if tilt > ph.torso_tilt_limit_deg or height < ph.torso_min_height_m:
                return

    def _still(self) -> bool:
        """Every joint and the torso's rotation slower than the settle threshold."""
        limit = self.physics.settle_velocity_rad_s
        ang = self.sim.torso_velocity()[1]
        return self.sim.max_joint_speed() < limit and float(np.abs(ang).max()) < limit

    def _judge(self, commanded_deg: float) -> tuple[bool, dict]:
        """Apply the stability criterion now; also return the workbook extras."""
        ph, sim = self.physics, self.sim
        zmp, polygon, margin = sim.support_state()
        if ph.sagittal_guide and zmp is not None:
            # the guide carries the frontal-plane moment: judge the ZMP fore and aft only
            margin = sagittal_margin(zmp, polygon)
        (_, _, height), tilt = sim.torso_pose()
        self._tilt = tilt
        ok = is_stable(
            margin, tilt, height,
            min_margin_m=ph.zmp_margin_m,
            max_tilt_deg=ph.torso_tilt_limit_deg,
            min_height_m=ph.torso_min_height_m,
        )
        zx, zy = (float("nan"), float("nan")) if zmp is None else (float(zmp[0]), float(zmp[1]))
        extras = {
            "commanded_deg": float(commanded_deg),
            "measured_deg": sim.joint_angle_deg(self.joint_name),
            "zmp_x_m": zx,
            "zmp_y_m": zy,
            "margin_m": float(margin),
            "stable": ok,
            "torque_nm": sim.joint_torque(self.joint_name),
            "sim_time_s": sim.sim_time_s,
        }
        return ok, extras

    def _nearest(self, angle_deg: float) -> int:
        return int(np.argmin(np.abs(self.grid_deg - angle_deg)))

    def _go(self, target: int) -> tuple[bool, dict]:
        """Command grid angle `target`, let physics settle, and judge the result."""
        cmd = float(self.grid_deg[target])
        self.sim.set_targets({self.joint_name: cmd})
        self._settle(self.physics.max_settle_s)
        return self._judge(cmd)

    # -------------------------------------------------------------- JointEnv hooks
    def _on_reset(self, start: int) -> None:
        """Restore the saved stance with the joint at grid_deg[start] (built once per start)."""
        if start not in self._starts:
            self._drop(self._last)
            self._last = self._starts[0]
            self._restore(self._last)
            for idx in range(1, start + 1):
                ok, _ = self._advance(idx)
                if not ok or self._nearest(self.sim.joint_angle_deg(self.joint_name)) != idx:
                    raise ModelError(
                        f"{self.joint_name} falls at {self.grid_deg[idx]:g} deg on its way to the "
                        f"start state {self.grid_deg[start]:g} deg; the balance settings "
                        "(physics.*) cannot hold it there: use the default physics settings or "
                        "start lower (task.execution_start)"
                    )
            self._starts[start] = self._last
            self._kept.add(self._last)
        self._drop(self._last)
        self._last = self._starts[start]
        self._restore(self._last)

    def _drive(self, state: int, target: int) -> Move:
        """Drive toward grid_deg[target]; the reached index is read from the measured angle."""
        ok, extras = self._advance(target, hold=target == state)
        if not ok:
            return Move(reached=state, stable=False, extras=extras)
        return Move(reached=self._nearest(extras["measured_deg"]), stable=True, extras=extras)

    # ----------------------------------------------------------------- snapshots
    def _advance(self, target: int, hold: bool = False) -> tuple[bool, dict]:
        """Drive to `target`; keep the result as the last stable state, or undo a fall.

        The simulation is deterministic, so driving to the same target from the same saved
        state always ends in the same state: that state is saved once and its handle reused
        (saveState costs about as much as a whole move). ``hold`` marks a stay.
        """
        ok, extras = self._go(target)
        if not ok:
            self._restore(self._last)
            return False, extras
        if hold:
            # a stable "stay" keeps the pose it started from: no new snapshot (a fall after it
            # restores the settled state before the stay, which it barely differs from)
            return True, extras
        key = (self._last, target)
        child = self._children.get(key)
        if child is None:
            child = self._save()
            if len(self._children) < MAX_KEPT_STATES:
                self._children[key] = child
                self._kept.add(child)
        self._drop(self._last)
        self._last = child
        return True, extras

    def _save(self) -> int:
        handle = self.sim.save()
        self._balance_deg[handle] = self.balance.base_deg
        return handle

    def _restore(self, handle: int) -> None:
        """Physics state, motor targets and the balance controller's memory, exactly."""
        self.sim.restore(handle)
        self.balance.base_deg = self._balance_deg[handle]

    def _drop(self, handle: int) -> None:
        """Free a snapshot that is neither a start state nor a remembered transition."""
        if handle not in self._kept:
            self.sim.forget(handle)
            self._balance_deg.pop(handle, None)

    def _picture(self) -> np.ndarray:
        """The robot balancing on its support leg, seen from its right side."""
        return self.sim.render_side(*PICTURE_SIZE, distance_m=2.6, ahead_m=0.0)

    def close(self) -> None:
        """Release the physics client."""
        self.sim.close()
        super().close()
