"""The walking world: the simulator's robot standing on both feet, a ball, and the questions
the walking controller asks (foot loads, torso pitch and rate, leg geometry) or the scorer
asks (toe and ankle positions, the ball).

The controller uses only what the robot could sense (encoders, IMU pitch and rate, foot force
sensors); the toe, ankle and ball positions are simulator truth, for scoring and records.
A walk is one continuous motion: nothing here saves or restores a state. ``pose`` and
``set_pose`` carry where every body is to a second world that only draws (the film's).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config.physics import PhysicsConfig
from biped_cli.sim import soles, stability
from biped_cli.sim.model import SIDES
from biped_cli.sim.simulator import Simulator


@dataclass(frozen=True)
class Motors:
    """Position-control settings of a walk's motors."""

    position_gain: float
    velocity_gain: float
    max_speed_rad_s: float


@dataclass(frozen=True)
class LegGeometry:
    """Sagittal lengths (m) read from the model: thigh, shank, and the foot box about the
    ankle (toe ahead, heel behind, height below)."""

    thigh_m: float
    shank_m: float
    ankle_to_toe_m: float
    ankle_to_heel_m: float
    foot_height_m: float
    half_width_m: float = 0.045


@dataclass
class FootLoads:
    """One ground-contact query: normal force (N) and force-weighted x moment per foot, the
    x of each foot's contact points, the first other link touching the ground, and the
    support polygon of the soles in contact: given (``support``, any points whose convex
    hull it is), or from the loaded soles' states as read (``soles``, with their ``box``;
    ``sim.soles``), so a walk can find every step's margin at once (``soles.sagittal_margins``)."""

    force: dict[str, float]
    moment: dict[str, float]
    xs: dict[str, list[float]]
    other_link: str | None
    support: np.ndarray | None = None
    soles: tuple = ()  # soles.SoleState of each loaded foot
    box: soles.SoleBox | None = None

    def zmp_x(self) -> float | None:
        """Centre of pressure x (m) of the foot contacts; None with no foot loaded.

        The quantity of ``stability.center_of_pressure``, summed per foot as ``foot_loads``
        reads the contacts: routed through that function the float sums reorder and the guided
        walk changes, so it stays."""
        total = self.force["left"] + self.force["right"]
        return (self.moment["left"] + self.moment["right"]) / total if total > 0 else None

    def support_points(self) -> np.ndarray:
        """The support polygon's points (x, y): the given ones, or the soles' corners."""
        if self.support is not None:
            return self.support
        return soles.corners(self.soles, self.box) if self.soles else np.zeros((0, 2))

    def zmp_margin(self) -> float:
        """Fore-aft distance (m) of the ZMP inside the support polygon of the soles in
        contact (+ inside): sagittal, because the guide holds the frontal plane."""
        zmp, points = self.zmp_x(), self.support_points()
        if zmp is None or len(points) == 0:
            return float("-inf")
        return stability.sagittal_margin((zmp, 0.0), points)

    def sole_centre_x(self, side: str) -> float | None:
        """Mid x (m) of one foot's contact points, or None without any."""
        pts = self.xs[side]
        return 0.5 * (min(pts) + max(pts)) if pts else None


class WalkWorld(Simulator):
    """The robot standing upright on both feet, ankles at x = 0, optionally guided."""

    def __init__(self, physics: PhysicsConfig, motors: Motors, guide: bool,
                 robot: str = "thesis10") -> None:
        super().__init__(physics, robot)
        self.motors = motors
        p = self._p
        self._foot = {s: self._link[f"{s}_foot"] for s in SIDES}
        self._side_of = {link: side for side, link in self._foot.items()}
        self._names = {v: k for k, v in self._link.items()}
        y = p.getLinkState(self._robot, self._foot["left"], computeForwardKinematics=1)[0][1]
        shape = p.getCollisionShapeData(self._robot, self._foot["left"])[0]
        centre_x = self._centre_offset_x("left")
        self.place({n: 0.0 for n in self.joint_names}, "left_foot", (centre_x, y))
        self.geometry = g = self._measure(shape[3])
        self.sole_box = soles.SoleBox(g.ankle_to_toe_m, g.ankle_to_heel_m, g.half_width_m,
                                      g.foot_height_m, physics.time_step_s)
        if guide:
            self.add_sagittal_guide()
        self.drive({n: 0.0 for n in self.joint_names})
        self._ball: int | None = None

    def _centre_offset_x(self, side: str) -> float:
        state = self._p.getLinkState(self._robot, self._foot[side], computeForwardKinematics=1)
        return state[0][0] - state[4][0]  # box centre ahead of the ankle (zero pose)

    def _measure(self, box) -> LegGeometry:
        p, r = self._p, self._robot
        frame = lambda link: np.array(  # noqa: E731
            p.getLinkState(r, self._link[link], computeForwardKinematics=1)[4]
        )
        hip, knee, ankle = frame("left_thigh"), frame("left_shank"), frame("left_foot")
        ahead = self._centre_offset_x("left")
        return LegGeometry(
            float(np.linalg.norm(hip - knee)), float(np.linalg.norm(knee - ankle)),
            ahead + box[0] / 2, box[0] / 2 - ahead, float(box[2]), float(box[1]) / 2,
        )

    def add_ball(self, x_m: float, y_m: float, radius_m: float, mass_kg: float) -> None:
        """A solid sphere resting on the ground with its centre above (x, y)."""
        p = self._p
        from biped_cli.sim import scene_assets  # OpenCV: only when a ball is placed

        shape = p.createCollisionShape(p.GEOM_SPHERE, radius=radius_m)
        paths = scene_assets.ensure_assets()
        self._dress(paths[scene_assets.GROUND_TEXTURE])
        look = p.createVisualShape(p.GEOM_MESH, meshScale=[radius_m] * 3, rgbaColor=(1, 1, 1, 1),
                                   fileName=str(paths[scene_assets.BALL_MESH]))
        self._ball = p.createMultiBody(
            baseMass=mass_kg, baseCollisionShapeIndex=shape, baseVisualShapeIndex=look,
            basePosition=[x_m, y_m, radius_m]
        )
        p.changeVisualShape(self._ball, -1, textureUniqueId=p.loadTexture(
            str(paths[scene_assets.BALL_TEXTURE])))
        p.changeDynamics(
            self._ball, -1, lateralFriction=self.physics.lateral_friction,
            rollingFriction=0.001, localInertiaDiagonal=[0.4 * mass_kg * radius_m**2] * 3,
        )

    def _dress(self, grass) -> None:
        """Give the ground the camera scene's grass (``sim.scene``: one tile per 2 m, as the
        plane's own texture coordinates repeat), so the side view and the torso camera show
        one world."""
        texture = self._p.loadTexture(str(grass))
        self._p.changeVisualShape(self._plane, -1, rgbaColor=(1, 1, 1, 1),
                                  textureUniqueId=texture)
        self._grass = grass

    def paint_ground(self) -> None:
        """From now on the side view draws the grass in closed form (``sim.ground``; the
        renderer draws the rest): for a world that only draws (the film's), since each view
        moves the plane away and back. A plane without the grass is left to the renderer."""
        grass = getattr(self, "_grass", None)
        if grass is not None:
            from biped_cli.sim import ground

            # pybullet_data's plane.urdf: plane100.obj, 100 m each way, one texture tile per 2 m
            self._painted = ground.load_ground(grass, 100.0, 2.0)

    def drive(self, angles_rad: dict[str, float], rates_rad_s: dict[str, float] | None = None):
        """Position control towards ``angles_rad`` with velocity feed-forward, within the
        effort limits (the motors' own constraint, no torque computed here)."""
        m, rates = self.motors, rates_rad_s or {}
        gains = (m.position_gain, m.velocity_gain, m.max_speed_rad_s)
        for name, q in angles_rad.items():
            self.motor(name, q, rates.get(name, 0.0), gains)

    def joint_angles_rad(self) -> dict[str, float]:
        """Encoder angles (rad) of every actuated joint."""
        states = self._p.getJointStates(self._robot, self._indices)
        return {n: s[0] for n, s in zip(self.joint_names, states)}

    def torso_position(self) -> tuple[float, float, float]:
        """Simulation truth: the torso's position (m) (``torso_pose`` without its tilt)."""
        return self._p.getBasePositionAndOrientation(self._robot)[0]

    def torso_pitch(self) -> tuple[float, float]:
        """IMU: torso pitch (rad, + leaning forward) and pitch rate (rad/s)."""
        _, orn = self._p.getBasePositionAndOrientation(self._robot)
        return self._p.getEulerFromQuaternion(orn)[1], self._p.getBaseVelocity(self._robot)[1][1]

    def torso_roll_deg(self) -> float:
        """Simulation truth: the torso's roll (deg; the sagittal guide holds it at 0)."""
        _, orn = self._p.getBasePositionAndOrientation(self._robot)
        return math.degrees(self._p.getEulerFromQuaternion(orn)[0])

    def foot_loads(self, support: bool = True) -> FootLoads:
        """Foot force sensors (and the fall test's other links) from one contact query;
        ``support`` False leaves the support polygon empty (a fall test needs none)."""
        force = {s: 0.0 for s in SIDES}
        moment = {s: 0.0 for s in SIDES}
        xs: dict[str, list[float]] = {s: [] for s in SIDES}
        other, side_of = None, self._side_of
        for c in self._p.getContactPoints(self._robot, self._plane):  # bodyA, bodyB
            if c[9] <= 0.0:
                continue
            side = side_of.get(c[3])
            if side is None:
                other = other or self._names[c[3]]
                continue
            force[side] += c[9]
            moment[side] += c[9] * c[6][0]
            xs[side].append(c[6][0])
        loaded = [s for s in SIDES if xs[s]] if support else []
        return FootLoads(force, moment, xs, other, None, self._soles(loaded), self.sole_box)

    def _soles(self, sides: list[str]) -> tuple:
        """These feet's ``soles.SoleState`` as PyBullet has them now (no numpy: a walk reads
        them every physics step and finds the margins at its end), both in one query."""
        if not sides:
            return ()
        p, foot = self._p, self._foot
        states = p.getLinkStates(self._robot, [foot[s] for s in sides], 1, 1)  # velocity, FK
        return tuple((st[4], p.getMatrixFromQuaternion(st[5]), st[6], st[7]) for st in states)

    def ankle_x(self, side: str) -> float:
        """True x (m) of a foot's ankle (simulator truth: scoring and records)."""
        return self._p.getLinkState(self._robot, self._foot[side], computeForwardKinematics=1)[4][0]

    def toe_x(self, side: str) -> float:
        """True x (m) of a foot's front edge, sole or top (simulator truth)."""
        p, g = self._p, self.geometry
        pos, orn = p.getLinkState(self._robot, self._foot[side], computeForwardKinematics=1)[4:6]
        return max(
            p.multiplyTransforms(pos, orn, [g.ankle_to_toe_m, 0.0, z], [0, 0, 0, 1])[0][0]
            for z in (0.0, -g.foot_height_m)
        )

    def leading_toe_x(self) -> float:
        """True x (m) of the front edge of the foot further ahead."""
        return max(self.toe_x(s) for s in SIDES)

    def ball_position(self) -> np.ndarray | None:
        """The ball's centre (m), or None without a ball."""
        if self._ball is None:
            return None
        return np.array(self._p.getBasePositionAndOrientation(self._ball)[0])

    def ball_xy(self) -> tuple[float, float] | None:
        """The ball centre's x and y (m) as floats (no numpy: the records ask every step), or
        None without a ball."""
        if self._ball is None:
            return None
        x, y, _ = self._p.getBasePositionAndOrientation(self._ball)[0]
        return x, y

    def ball_touched(self) -> bool:
        """True while any robot link touches the ball."""
        return self._ball is not None and bool(self._p.getContactPoints(self._robot, self._ball))

    def torso_speed(self) -> float:
        """Magnitude of the torso's linear velocity (m/s)."""
        return float(np.linalg.norm(self._p.getBaseVelocity(self._robot)[0]))

    def pose(self) -> tuple:
        """Where every body is: the robot's base and joint positions, the ball's base (None
        without one); what a second world built the same way needs to draw this one."""
        p, r = self._p, self._robot
        joints = tuple(s[0] for s in p.getJointStates(r, range(p.getNumJoints(r))))
        ball = None if self._ball is None else p.getBasePositionAndOrientation(self._ball)
        return p.getBasePositionAndOrientation(r), joints, ball

    def set_pose(self, pose: tuple) -> None:
        """Put every body where another world's ``pose()`` says, to draw it: PyBullet's reset
        functions, so never in a world that walks."""
        (base, joints, ball), p, r = pose, self._p, self._robot
        p.resetBasePositionAndOrientation(r, *base)
        for j, q in enumerate(joints):
            p.resetJointState(r, j, q)
        if ball is not None:
            p.resetBasePositionAndOrientation(self._ball, *ball)
