"""Construction of a scene: placing the robot on the ground, and the sagittal guide.

Both use PyBullet's reset functions and are called only while a world is being built, never
during an episode's or a walk's motion.
"""

from __future__ import annotations

import math


def place(p, robot: int, joints: dict[str, int], foot_link: int, angles_deg: dict[str, float],
          foot_xy: tuple[float, float]) -> None:
    """Pose ``robot`` at ``angles_deg`` with the sole of ``foot_link`` flat at ``foot_xy``."""
    p.resetBasePositionAndOrientation(robot, [0, 0, 0], [0, 0, 0, 1])
    for name, deg in angles_deg.items():
        p.resetJointState(robot, joints[name], math.radians(deg), 0.0)
    p.resetBaseVelocity(robot, [0, 0, 0], [0, 0, 0])
    shapes = p.getCollisionShapeData(robot, foot_link)
    half_h = shapes[0][3][2] / 2.0
    state = p.getLinkState(robot, foot_link, computeForwardKinematics=1)
    # inertial frame of the foot = box centre; the sole is half a box height below it
    foot_pos, foot_orn = state[0], state[1]
    yaw = p.getEulerFromQuaternion(foot_orn)[2]
    want_orn = p.getQuaternionFromEuler([0, 0, yaw])
    want_pos = [foot_xy[0], foot_xy[1], half_h + 1e-4]
    inv_pos, inv_orn = p.invertTransform(foot_pos, foot_orn)
    rel_pos, rel_orn = p.multiplyTransforms(inv_pos, inv_orn, [0, 0, 0], [0, 0, 0, 1])
    base_pos, base_orn = p.multiplyTransforms(want_pos, want_orn, rel_pos, rel_orn)
    p.resetBasePositionAndOrientation(robot, base_pos, base_orn)


def add_sagittal_guide(p, robot: int) -> int:
    """Hold the torso in its current sagittal plane, like a planarizing boom; the guide's id.

    A massless x-slide, z-slide and pitch hinge, fixed to the torso: the robot stays free to
    move forward, up and to pitch (and so to fall forward or backward), while roll, yaw and
    sideways motion are carried by the guide.
    """
    pos, orn = p.getBasePositionAndOrientation(robot)
    pitch = p.getEulerFromQuaternion(orn)[1]
    n = 3
    body = p.createMultiBody(
        baseMass=0.0,
        basePosition=[0.0, pos[1], 0.0],
        linkMasses=[1e-3] * n,
        linkCollisionShapeIndices=[-1] * n,
        linkVisualShapeIndices=[-1] * n,
        linkPositions=[[0, 0, 0]] * n,
        linkOrientations=[[0, 0, 0, 1]] * n,
        linkInertialFramePositions=[[0, 0, 0]] * n,
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
        linkParentIndices=[0, 1, 2],
        linkJointTypes=[p.JOINT_PRISMATIC, p.JOINT_PRISMATIC, p.JOINT_REVOLUTE],
        linkJointAxis=[[1, 0, 0], [0, 0, 1], [0, 1, 0]],
    )
    for j, q in enumerate((pos[0], pos[2], pitch)):
        # shape-less links get zero inertia, which locks the hinge: give them a little
        p.changeDynamics(body, j, localInertiaDiagonal=[1e-5] * 3)
        p.resetJointState(body, j, q, 0.0)
        p.setJointMotorControl2(body, j, p.VELOCITY_CONTROL, force=0.0)
    cid = p.createConstraint(
        body, 2, robot, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0, 0, 0],
        childFrameOrientation=p.getQuaternionFromEuler([0.0, 0.0, 0.0]),
    )
    p.changeConstraint(cid, maxForce=1e5)
    p.resetBasePositionAndOrientation(robot, pos, p.getQuaternionFromEuler([0.0, pitch, 0.0]))
    return body
