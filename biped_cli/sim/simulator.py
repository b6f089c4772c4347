"""The simulator: one robot on a plane in its own PyBullet client, asked named questions.

It loads the plane and the biped, drives joints by position control, and answers joint
angles, torso pose, contacts, CoM, ZMP and support margin. Environments and the walking layer
ask; they never call pybullet themselves. The client comes from ``sim.client``.
"""

# size: one class of named queries over one client; its halves share every private index

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped_cli.config.physics import PhysicsConfig
from biped_cli.errors import ConfigError, ModelError
from biped_cli.sim import guide, stability
from biped_cli.sim.client import connect, pybullet, pybullet_data
from biped_cli.sim.model import (
    JOINT_NAMES,
    REQUIRED_LINKS,
    SIDES,
    check_urdf,
    leg_joint_names,
    resolve_urdf,
)

__all__ = ["Contact", "JOINT_NAMES", "Simulator", "leg_joint_names", "resolve_urdf"]


@dataclass(frozen=True)
class Contact:
    """One robot-ground contact point: which link, where on the ground, how hard."""

    link: str
    position: tuple[float, float, float]
    normal_force_n: float


class Simulator:
    """One robot on a plane in its own PyBullet DIRECT client."""

    def __init__(self, physics: PhysicsConfig, robot: str = "thesis10") -> None:
        problems = physics.validate()
        if problems:
            raise ConfigError("; ".join(problems))
        self.physics = physics
        urdf = resolve_urdf(physics.urdf, robot)
        check_urdf(urdf)
        self._p = connect()
        p = self._p
        p.setPhysicsEngineParameter(
            fixedTimeStep=physics.time_step_s,
            numSolverIterations=physics.solver_iterations,
            deterministicOverlappingPairs=1,
        )
        p.setGravity(0.0, 0.0, -physics.gravity_mps2)
        self._plane = p.loadURDF(str(Path(pybullet_data.getDataPath()) / "plane.urdf"))
        flags = (
            p.URDF_USE_INERTIA_FROM_FILE
            | p.URDF_USE_SELF_COLLISION
            | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        )
        try:
            self._robot = p.loadURDF(str(urdf), [0.0, 0.0, 0.0], flags=flags)
        except pybullet.error:
            self.close()
            raise ModelError(f"PyBullet could not load the URDF file {urdf}") from None
        self._index_model(urdf)
        self._exclude_through_shapeless()
        self._mass_links = [-1] + list(range(p.getNumJoints(self._robot)))
        self._masses = np.array([p.getDynamicsInfo(self._robot, i)[0] for i in self._mass_links])
        self._apply_dynamics()
        self._targets: dict[str, float] = {}
        self._saved: dict[int, tuple[dict[str, float], int]] = {}
        self._steps = 0
        self._guide = None

    # ----------------------------------------------------------------- set-up
    def _index_model(self, urdf: Path) -> None:
        """Name → index maps of joints and links; ModelError if the biped's parts are missing."""
        p = self._p
        self._joint: dict[str, int] = {}
        self._link: dict[str, int] = {"torso": -1}
        self._limits: dict[str, tuple[float, float]] = {}
        self._effort: dict[str, float] = {}
        for j in range(p.getNumJoints(self._robot)):
            info = p.getJointInfo(self._robot, j)
            name, link = info[1].decode(), info[12].decode()
            self._link[link] = j
            if info[2] == p.JOINT_REVOLUTE:
                self._joint[name] = j
                self._limits[name] = (info[8], info[9])
                self._effort[name] = info[10]
        missing = [n for n in JOINT_NAMES if n not in self._joint]
        if missing:
            self.close()
            raise ModelError(
                f"URDF {urdf} lacks joint {missing[0]}; it has: {', '.join(self._joint) or 'none'}"
            )
        missing = [n for n in REQUIRED_LINKS if n not in self._link]
        if missing:
            self.close()
            raise ModelError(
                f"URDF {urdf} lacks link {missing[0]}; it has: {', '.join(self._link)}"
            )
        # every actuated joint in model order: the thesis's ten, and any the model adds
        self.joint_names = tuple(self._joint)
        self._indices = [self._joint[n] for n in self.joint_names]
        for side in SIDES:
            for name, cap in self.physics.effort_limits_n_m.by_joint(side).items():
                urdf_cap = self._effort[name]
                self._effort[name] = min(cap, urdf_cap) if urdf_cap > 0 else cap

    def _apply_dynamics(self) -> None:
        p, ph = self._p, self.physics
        contact = {}
        if ph.contact_stiffness_n_per_m > 0:
            contact = dict(
                contactStiffness=ph.contact_stiffness_n_per_m,
                contactDamping=ph.contact_damping_n_s_per_m,
            )
        p.changeDynamics(self._plane, -1, lateralFriction=ph.lateral_friction, **contact)
        for link in self._mass_links:
            p.changeDynamics(self._robot, link, lateralFriction=ph.lateral_friction, **contact)
        for name in self.joint_names:
            p.changeDynamics(self._robot, self._joint[name], jointDamping=ph.joint_damping_n_m_s)

    def _exclude_through_shapeless(self) -> None:
        """No collision between two links joined through a link without a collision shape
        (biped12's shank and foot around the ankle-roll link): they are adjacent in the
        mechanism, as parent and child are."""
        p, r = self._p, self._robot
        for j in range(p.getNumJoints(r)):
            parent = p.getJointInfo(r, j)[16]
            if parent < 0 or p.getCollisionShapeData(r, parent):
                continue
            grand = p.getJointInfo(r, parent)[16]
            if p.getCollisionShapeData(r, j) and (grand < 0 or p.getCollisionShapeData(r, grand)):
                p.setCollisionFilterPair(r, r, j, grand, 0)

    def joint_index(self, name: str) -> int:
        """PyBullet index of a named joint; ModelError naming the known joints otherwise."""
        try:
            return self._joint[name]
        except KeyError:
            raise ModelError(
                f"unknown joint {name!r}; the model has: {', '.join(self._joint)}"
            ) from None

    def joint_limits_deg(self, name: str) -> tuple[float, float]:
        """URDF lower/upper limit of a joint (deg)."""
        lo, hi = self._limits[self._joint_name(name)]
        return math.degrees(lo), math.degrees(hi)

    def _joint_name(self, name: str) -> str:
        self.joint_index(name)
        return name

    def place(self, angles_deg: dict[str, float], foot: str, foot_xy: tuple[float, float]) -> None:
        """Teleport the robot to a pose with `foot`'s sole flat on the ground at `foot_xy`.

        Construction only: it uses PyBullet's reset functions, which are not part of a
        reproducible episode. Episodes start from `restore()` of a state saved after this; a
        walk starts from it and is never reset again.
        """
        guide.place(self._p, self._robot, self._joint, self._link[foot], angles_deg, foot_xy)
        self.set_targets(angles_deg)

    def add_sagittal_guide(self) -> None:
        """Hold the torso in its current sagittal plane, like a planarizing boom (see
        ``sim.guide``). Call once, after `place()`."""
        self._guide = guide.add_sagittal_guide(self._p, self._robot)

    # ---------------------------------------------------------------- control
    def set_targets(self, angles_deg: dict[str, float]) -> None:
        """Hold the named joints at these angles (deg) by position control within effort limits."""
        self._targets.update({n: float(d) for n, d in angles_deg.items()})
        self._command(list(angles_deg))

    def _command(self, names: list[str]) -> None:
        ph = self.physics
        gains = (ph.position_gain, ph.velocity_gain, ph.max_joint_speed_rad_s)
        for n in names:
            self.motor(n, math.radians(self._targets[n]), 0.0, gains)

    def motor(self, name: str, target_rad: float, rate_rad_s: float,
              gains: tuple[float, float, float]) -> None:
        """The one motor command (``set_targets`` and ``WalkWorld.drive``): position control
        towards ``target_rad`` with velocity feed-forward ``rate_rad_s``, within the joint's
        effort limit; ``gains`` are (position gain, velocity gain, max speed rad/s)."""
        kp, kd, max_speed = gains
        # positional (targetPosition, targetVelocity, force, positionGain, velocityGain,
        # maxVelocity): a walk commands ~26 000 of these, and keywords cost twice the call
        self._p.setJointMotorControl2(self._robot, self.joint_index(name),
                                      pybullet.POSITION_CONTROL, target_rad, rate_rad_s,
                                      self._effort[name], kp, kd, max_speed)

    def step(self, n: int = 1) -> None:
        """Advance the simulation by n fixed time steps."""
        step = self._p.stepSimulation
        for _ in range(n):
            step()
        self._steps += n

    @property
    def sim_time_s(self) -> float:
        """Simulated time since construction (s); restored together with the state."""
        return self._steps * self.physics.time_step_s

    def save(self) -> int:
        """Snapshot the full physics state and the motor targets; returns a handle."""
        sid = self._p.saveState()
        self._saved[sid] = (dict(self._targets), self._steps)
        return sid

    def restore(self, handle: int) -> None:
        """Return exactly to a saved snapshot (positions, velocities, contacts, targets)."""
        targets, steps = self._saved[handle]
        self._p.restoreState(stateId=handle)
        self._targets = dict(targets)
        self._steps = steps
        self._command(list(self._targets))

    def forget(self, handle: int) -> None:
        """Free a saved snapshot."""
        if self._saved.pop(handle, None) is not None:
            self._p.removeState(handle)

    # ---------------------------------------------------------------- queries
    def joint_angle_deg(self, name: str) -> float:
        """Measured angle (deg) of one joint."""
        return math.degrees(self._p.getJointState(self._robot, self.joint_index(name))[0])

    def max_joint_speed(self) -> float:
        """Largest absolute joint velocity (rad/s) over all actuated joints."""
        states = self._p.getJointStates(self._robot, self._indices)
        return max(abs(s[1]) for s in states)

    def joint_torque(self, name: str) -> float:
        """Motor torque (N m) applied to a joint in the last step."""
        return self._p.getJointState(self._robot, self.joint_index(name))[3]

    def torso_pose(self) -> tuple[tuple[float, float, float], float]:
        """Torso position (m) and its tilt from vertical (deg)."""
        pos, orn = self._p.getBasePositionAndOrientation(self._robot)
        m = self._p.getMatrixFromQuaternion(orn)
        return tuple(pos), math.degrees(math.acos(max(-1.0, min(1.0, m[8]))))

    def torso_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Torso linear (m/s) and angular (rad/s) velocity, world frame."""
        lin, ang = self._p.getBaseVelocity(self._robot)
        return np.array(lin), np.array(ang)

    def link_position(self, link: str) -> np.ndarray:
        """World position (m) of a link's centre of mass."""
        if link == "torso":
            return np.array(self._p.getBasePositionAndOrientation(self._robot)[0])
        if link not in self._link:
            raise ModelError(f"unknown link {link!r}; the model has: {', '.join(self._link)}")
        return np.array(
            self._p.getLinkState(self._robot, self._link[link], computeForwardKinematics=1)[0]
        )

    def sole_center(self, foot: str) -> np.ndarray:
        """World (x, y) of a foot's sole centre."""
        return self.link_position(f"{foot}_foot")[:2]

    def center_of_mass(self) -> np.ndarray:
        """Whole-robot centre of mass (m, world frame)."""
        base = self._p.getBasePositionAndOrientation(self._robot)[0]
        links = self._p.getLinkStates(self._robot, self._mass_links[1:], computeForwardKinematics=1)
        pos = np.array([base] + [s[0] for s in links])
        return self._masses @ pos / self._masses.sum()

    def foot_contacts(self) -> list[Contact]:
        """Contacts between the robot and the ground (any link, named)."""
        names = {v: k for k, v in self._link.items()}
        return [
            Contact(names[c[3]], tuple(c[6]), c[9])
            for c in self._p.getContactPoints(bodyA=self._robot, bodyB=self._plane)
            if c[9] > 0.0
        ]

    def support_state(self) -> tuple[np.ndarray | None, np.ndarray, float]:
        """ZMP, support polygon and signed margin (m, + inside) from one contact query."""
        contacts = self.foot_contacts()
        if not contacts:
            return None, np.zeros((0, 2)), float("-inf")
        pts = np.array([c.position for c in contacts])
        zmp = stability.center_of_pressure(pts, np.array([c.normal_force_n for c in contacts]))
        hull = stability.convex_hull(pts[:, :2])
        margin = float("-inf") if zmp is None else stability.signed_distance(zmp, hull)
        return zmp, hull, margin

    def camera_pose(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Camera position, viewing direction and up vector (world frame) of `camera_link`."""
        state = self._p.getLinkState(
            self._robot, self._link["camera_link"], computeForwardKinematics=1
        )
        m = np.array(self._p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.array(state[4]), m[:, 0], m[:, 2]

    _painted = None  # the ground drawn in closed form (sim.ground), in a world that only draws

    def render_side(self, width: int, height: int, distance_m: float = 2.6,
                    ahead_m: float = 0.4, azimuth_deg: float = 0.0) -> np.ndarray:
        """An RGB frame (H, W, 3) of the robot from its right side, looking at a point
        ``ahead_m`` in front of its torso (walking to the right), from ``distance_m`` away;
        ``azimuth_deg`` turns the camera that far round toward the robot's front."""
        p = self._p
        x = float(p.getBasePositionAndOrientation(self._robot)[0][0])
        target = [x + ahead_m, 0.0, 0.55]
        a = math.radians(azimuth_deg)
        eye = [target[0] + distance_m * math.sin(a), -distance_m * math.cos(a), 0.75]
        view = p.computeViewMatrix(eye, target, [0, 0, 1])
        proj = p.computeProjectionMatrixFOV(50.0, width / height, 0.05, 20.0)
        if self._painted is None:
            rgba = p.getCameraImage(width, height, viewMatrix=view, projectionMatrix=proj,
                                    renderer=p.ER_TINY_RENDERER, shadow=0,
                                    flags=p.ER_NO_SEGMENTATION_MASK)[2]  # same RGB, ~10 % sooner
            return np.asarray(rgba, np.uint8).reshape(height, width, 4)[..., :3].copy()
        from biped_cli.sim import ground  # the plane drawn in closed form (paint_ground)

        p.resetBasePositionAndOrientation(self._plane, (0, 0, -1000.0), (0, 0, 0, 1))
        _, _, rgba, depth, seg = p.getCameraImage(
            width, height, viewMatrix=view, projectionMatrix=proj, renderer=p.ER_TINY_RENDERER,
            shadow=0)
        p.resetBasePositionAndOrientation(self._plane, (0, 0, 0), (0, 0, 0, 1))
        rgb = np.asarray(rgba, np.uint8).reshape(height, width, 4)[..., :3].copy()
        column = (np.asarray(m, float).reshape(4, 4).T for m in (view, proj))
        ground.underlay(self._painted, ground.DEFAULT_LIGHT, *column, rgb,
                        np.array(depth, np.float32).reshape(height, width),
                        np.array(seg, np.int32).reshape(height, width), self._plane)
        return rgb

    def close(self) -> None:
        """Disconnect the client; the simulator is unusable afterwards."""
        if getattr(self, "_p", None) is not None:
            try:
                self._p.disconnect()
            except pybullet.error:
                pass
            self._p = None

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
