"""The free-walking world: the walking world without a guide, asked 3-D questions.

A free walker needs the torso's whole attitude and rates (its IMU), each foot's pose and
force (its force sensors), the whole-body centre of mass (truth, for records and scoring),
the masses and link offsets of the model (for the walker's own kinematic CoM model), and a
way to push the robot. The soles get spinning friction: box soles otherwise load on one or
two corners and slip in yaw when the robot turns. As everywhere in a walk, nothing here saves
or restores a state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config.physics import PhysicsConfig
from biped_cli.sim.model import SIDES
from biped_cli.sim.walkworld import Motors, WalkWorld

# the links of one leg whose masses ride on each frame of the walker's leg kinematics
LEG_FRAMES = {"hip_yaw_link": "hip", "hip_roll_link": "hip", "thigh": "thigh",
              "shank": "shank", "ankle_link": "foot", "foot": "foot"}


@dataclass(frozen=True)
class MassLayout:
    """Where the mass is, per frame: the torso's lumped mass and CoM (torso frame), and per
    leg frame (hip, thigh, shank, foot) a list of (mass kg, CoM in that frame)."""

    torso_kg: float
    torso_com_m: np.ndarray
    legs: dict[str, list[tuple[float, np.ndarray]]]
    hip_offset_m: dict[str, np.ndarray]  # hip point in the torso frame, per side


@dataclass(frozen=True)
class FootState:
    """One foot, simulator truth: ankle point (m), rotation, normal force (N) and centre of
    pressure (m, None unloaded)."""

    ankle_m: np.ndarray
    rotation: np.ndarray
    force_n: float
    cop_m: np.ndarray | None


class FreeWorld(WalkWorld):
    """The robot on both feet, free (no guide), with the 3-D queries of a free walker."""

    def __init__(self, physics: PhysicsConfig, motors: Motors, robot: str,
                 spinning_friction: float) -> None:
        super().__init__(physics, motors, guide=False, robot=robot)
        for side in SIDES:
            self._p.changeDynamics(self._robot, self._foot[side],
                                   spinningFriction=spinning_friction)
        self._push: tuple[np.ndarray, int] | None = None

    def mass_layout(self) -> MassLayout:
        """The model's masses by the frames of the walker's kinematics."""
        p, r = self._p, self._robot
        frames = {}
        for link, j in self._link.items():
            frames[link] = (p.getDynamicsInfo(r, j)[0], np.array(p.getDynamicsInfo(r, j)[3]))
        torso_kg, torso_moment = 0.0, np.zeros(3)
        legs: dict[str, list] = {s: [] for s in SIDES}
        hips = {}
        for link, (mass, local) in frames.items():
            side, _, base = link.partition("_")
            if side in SIDES and base in LEG_FRAMES:
                legs[side].append((LEG_FRAMES[base], mass, local))
                continue
            pos = self._link_in_torso(link) + local if link != "torso" else local
            torso_kg += mass
            torso_moment += mass * pos
        for side in SIDES:
            hips[side] = self._link_in_torso(f"{side}_hip_yaw_link")
        return MassLayout(torso_kg, torso_moment / torso_kg, legs, hips)

    def _link_in_torso(self, link: str) -> np.ndarray:
        """A link frame's origin in the torso frame, at the current pose (fixed links)."""
        p = self._p
        pos, orn = p.getBasePositionAndOrientation(self._robot)
        st = p.getLinkState(self._robot, self._link[link], computeForwardKinematics=1)
        inv = p.invertTransform(pos, orn)
        return np.array(p.multiplyTransforms(inv[0], inv[1], st[4], [0, 0, 0, 1])[0])

    def base_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Torso position (m), rotation (3x3), linear (m/s) and angular (rad/s) velocity."""
        p = self._p
        pos, orn = p.getBasePositionAndOrientation(self._robot)
        lin, ang = p.getBaseVelocity(self._robot)
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return np.array(pos), rot, np.array(lin), np.array(ang)

    def feet(self) -> dict[str, FootState]:
        """Both feet, from one contact query."""
        p, r = self._p, self._robot
        force = {s: 0.0 for s in SIDES}
        moment = {s: np.zeros(3) for s in SIDES}
        side_of = {v: k for k, v in self._foot.items()}
        for c in p.getContactPoints(bodyA=r, bodyB=self._plane):
            side = side_of.get(c[3])
            if side is not None and c[9] > 0.0:
                force[side] += c[9]
                moment[side] += c[9] * np.array(c[6])
        out = {}
        for side in SIDES:
            st = p.getLinkState(r, self._foot[side], computeForwardKinematics=1)
            rot = np.array(p.getMatrixFromQuaternion(st[5])).reshape(3, 3)
            cop = moment[side] / force[side] if force[side] > 0 else None
            out[side] = FootState(np.array(st[4]), rot, force[side], cop)
        return out

    def com(self) -> tuple[np.ndarray, np.ndarray]:
        """Whole-body centre of mass (m) and its velocity (m/s), simulator truth."""
        p, r = self._p, self._robot
        pos, _ = p.getBasePositionAndOrientation(r)
        lin, _ = p.getBaseVelocity(r)
        links = p.getLinkStates(r, self._mass_links[1:], computeForwardKinematics=1,
                                computeLinkVelocity=1)
        m = self._masses
        xs = np.array([pos] + [s[0] for s in links])
        vs = np.array([lin] + [s[6] for s in links])
        return m @ xs / m.sum(), m @ vs / m.sum()

    def render_follow(self, width: int, height: int, distance_m: float = 2.4) -> np.ndarray:
        """An RGB frame (H, W, 3) from a camera that follows the robot, behind its right
        shoulder, looking where it walks."""
        p = self._p
        pos, orn = p.getBasePositionAndOrientation(self._robot)
        yaw = p.getEulerFromQuaternion(orn)[2]
        side = yaw - 2.2  # behind and to the right
        target = [pos[0] + 0.3 * math.cos(yaw), pos[1] + 0.3 * math.sin(yaw), 0.5]
        eye = [pos[0] + distance_m * math.cos(side), pos[1] + distance_m * math.sin(side), 1.3]
        view = p.computeViewMatrix(eye, target, [0, 0, 1])
        proj = p.computeProjectionMatrixFOV(50.0, width / height, 0.05, 20.0)
        rgba = p.getCameraImage(width, height, viewMatrix=view, projectionMatrix=proj,
                                renderer=p.ER_TINY_RENDERER, shadow=0)[2]
        return np.asarray(rgba, np.uint8).reshape(height, width, 4)[..., :3].copy()

    def push(self, force_n: np.ndarray, ticks: int) -> None:
        """Apply a horizontal force (N, world) to the torso's centre for the next ``ticks``
        physics steps."""
        self._push = (np.asarray(force_n, float), int(ticks))

    def step(self, n: int = 1) -> None:
        """Advance the simulation, applying a push while one lasts."""
        for _ in range(n):
            if self._push is not None:
                force, left = self._push
                pos, _ = self._p.getBasePositionAndOrientation(self._robot)
                self._p.applyExternalForce(self._robot, -1, force.tolist(), pos,
                                           self._p.WORLD_FRAME)
                self._push = (force, left - 1) if left > 1 else None
            super().step()
