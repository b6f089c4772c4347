"""A bare PyBullet walk loop, the reference ``bench_walk.py`` measures the walk against.

The same URDF on PyBullet's plane, the same time step, solver iterations and self-collision
flags, a sagittal guide of the same kind (x slide, z slide, pitch hinge fixed to the torso),
and per physics step what a controller needs at the least: position targets for the pitch
joints (a sinusoidal gait), one step, the joint states, the torso pose and the ground
contacts. No camera, no side view, no records. Only pybullet and the standard library.

``replay_walk`` is the second reference: the walk's own motor commands, recorded from a walk,
replayed open-loop by raw PyBullet calls on a world built as the walk builds its own (so the
physics does exactly the walk's work: the replay ends where the walk ended), with the bare
loop's queries per step.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import pybullet
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

PITCH = ("hip_pitch", "knee_pitch", "ankle_pitch")


def _guide(p, robot: int) -> None:
    pos, _ = p.getBasePositionAndOrientation(robot)
    body = p.createMultiBody(
        baseMass=0.0, basePosition=[0.0, pos[1], 0.0], linkMasses=[1e-3] * 3,
        linkCollisionShapeIndices=[-1] * 3, linkVisualShapeIndices=[-1] * 3,
        linkPositions=[[0, 0, 0]] * 3, linkOrientations=[[0, 0, 0, 1]] * 3,
        linkInertialFramePositions=[[0, 0, 0]] * 3,
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * 3, linkParentIndices=[0, 1, 2],
        linkJointTypes=[p.JOINT_PRISMATIC, p.JOINT_PRISMATIC, p.JOINT_REVOLUTE],
        linkJointAxis=[[1, 0, 0], [0, 0, 1], [0, 1, 0]],
    )
    for j, q in enumerate((pos[0], pos[2], 0.0)):
        p.changeDynamics(body, j, localInertiaDiagonal=[1e-5] * 3)
        p.resetJointState(body, j, q, 0.0)
        p.setJointMotorControl2(body, j, p.VELOCITY_CONTROL, force=0.0)
    cid = p.createConstraint(body, 2, robot, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0, 0, 0])
    p.changeConstraint(cid, maxForce=1e5)


def bare_walk(urdf: Path, simulated_s: float, time_step_s: float, solver_iterations: int,
              period_s: float = 1.2) -> tuple[float, int]:
    """Step a guided gait for ``simulated_s``; (wall seconds, physics steps)."""
    t0 = time.perf_counter()
    p = BulletClient(connection_mode=pybullet.DIRECT)
    p.setPhysicsEngineParameter(fixedTimeStep=time_step_s, numSolverIterations=solver_iterations,
                                deterministicOverlappingPairs=1)
    p.setGravity(0.0, 0.0, -9.81)
    plane = p.loadURDF(str(Path(pybullet_data.getDataPath()) / "plane.urdf"))
    flags = (p.URDF_USE_INERTIA_FROM_FILE | p.URDF_USE_SELF_COLLISION
             | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT)
    robot = p.loadURDF(str(urdf), [0.0, 0.0, 0.6], flags=flags)
    index = {p.getJointInfo(robot, j)[1].decode(): j for j in range(p.getNumJoints(robot))}
    joints = [index[f"{side}_{name}"] for side in ("left", "right") for name in PITCH]
    _guide(p, robot)
    steps = round(simulated_s / time_step_s)
    for k in range(steps):
        phase = 2 * math.pi * k * time_step_s / period_s
        swing = [0.3 * math.sin(phase), 0.4 * max(0.0, math.sin(phase)), -0.1 * math.sin(phase)]
        other = [-v for v in swing]
        p.setJointMotorControlArray(robot, joints, p.POSITION_CONTROL,
                                    targetPositions=swing + other, forces=[30.0] * 6)
        p.stepSimulation()
        p.getJointStates(robot, joints)
        p.getBasePositionAndOrientation(robot)
        p.getContactPoints(robot, plane)
    p.disconnect()
    return time.perf_counter() - t0, steps


def replay_walk(p, robot: int, plane: int, joints: dict[str, int], effort: dict[str, float],
                gains: tuple[float, float, float], commands: list) -> tuple[float, float, tuple]:
    """Step ``commands`` (per physics step: angles and rates by joint name) with one
    position-control call per joint, the walk's gains and effort limits; (wall s of the loop,
    of it stepSimulation, the torso's final position)."""
    kp, kd, max_speed = gains
    control, step = pybullet.POSITION_CONTROL, p.stepSimulation
    indices, stepping = list(joints.values()), 0.0
    t0 = time.perf_counter()
    for angles, rates in commands:
        for name, q in angles.items():
            p.setJointMotorControl2(robot, joints[name], control, q, rates.get(name, 0.0),
                                    effort[name], kp, kd, max_speed)
        t1 = time.perf_counter()
        step()
        stepping += time.perf_counter() - t1
        p.getJointStates(robot, indices)
        p.getBasePositionAndOrientation(robot)
        p.getContactPoints(robot, plane)
    wall = time.perf_counter() - t0
    return wall, stepping, p.getBasePositionAndOrientation(robot)[0]
