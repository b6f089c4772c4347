"""Closed-form inverse kinematics of a 6-DOF leg: hip yaw-roll-pitch, knee, ankle pitch-roll.

The three hip axes meet at the hip point and the two ankle axes at the ankle point (the
biped12 model), so a leg's six angles follow in closed form from where the foot must be
relative to the pelvis (Kajita et al., *Introduction to Humanoid Robotics*, ch. 2). Angles
are computed about right-handed +z, +x, +y axes and then mapped onto the URDF's mirrored
axes (``to_urdf``). Pure numbers: rotations are 3x3 arrays, positions metres.
"""

from __future__ import annotations

import math

import numpy as np

IK_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")
# URDF axis sign of each joint against the right-handed convention used here, per side
# (urdf/tools/make_urdf.py: yaw and roll mirrored, pitch joints about -y except the knee)
_URDF_SIGN = {
    "left": (1.0, 1.0, -1.0, 1.0, -1.0, 1.0),
    "right": (-1.0, -1.0, -1.0, 1.0, -1.0, -1.0),
}


def rot_x(a: float) -> np.ndarray:
    """Rotation about +x by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation about +y by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Rotation about +z by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def leg_ik(hip_m: np.ndarray, torso_r: np.ndarray, ankle_m: np.ndarray, foot_r: np.ndarray,
           thigh_m: float, shank_m: float) -> tuple[float, ...]:
    """The six right-handed angles (rad) putting the ankle point at ``ankle_m`` with the foot
    turned ``foot_r``, from the hip point ``hip_m`` of a torso turned ``torso_r``. A target
    beyond reach is met with the leg straight."""
    r = foot_r.T @ (np.asarray(hip_m) - np.asarray(ankle_m))  # ankle to hip, foot frame
    reach = float(np.linalg.norm(r))
    a, b = thigh_m, shank_m
    c = min(reach, a + b - 1e-6)
    cos_k = (a * a + b * b - c * c) / (2.0 * a * b)
    knee = math.pi - math.acos(max(-1.0, min(1.0, cos_k)))
    alpha = math.atan2(a * math.sin(knee), a * math.cos(knee) + b)
    ankle_pitch = -math.atan2(r[0], math.copysign(math.hypot(r[1], r[2]), r[2])) - alpha
    ankle_roll = math.atan2(r[1], r[2])
    hip = torso_r.T @ foot_r @ rot_x(-ankle_roll) @ rot_y(-(knee + ankle_pitch))
    yaw = math.atan2(-hip[0, 1], hip[1, 1])
    roll = math.atan2(hip[2, 1], math.hypot(hip[0, 1], hip[1, 1]))
    pitch = math.atan2(-hip[2, 0], hip[2, 2])
    return yaw, roll, pitch, knee, ankle_pitch, ankle_roll


def to_urdf(side: str, angles: tuple[float, ...]) -> dict[str, float]:
    """Right-handed IK angles to the URDF joint targets (rad) of one leg, by joint name."""
    return {f"{side}_{j}": s * q for j, s, q in zip(IK_JOINTS, _URDF_SIGN[side], angles)}


def from_urdf(side: str, q: dict[str, float]) -> tuple[float, ...]:
    """URDF joint angles (rad) of one leg to the right-handed convention of ``leg_ik``."""
    return tuple(s * q[f"{side}_{j}"] for j, s in zip(IK_JOINTS, _URDF_SIGN[side]))


def leg_fk(hip_m: np.ndarray, torso_r: np.ndarray, angles: tuple[float, ...],
           thigh_m: float, shank_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Ankle point (m) and foot rotation from the hip point and the six right-handed angles."""
    yaw, roll, pitch, knee, ankle_pitch, ankle_roll = angles
    thigh = torso_r @ rot_z(yaw) @ rot_x(roll) @ rot_y(pitch)
    shank = thigh @ rot_y(knee)
    ankle = np.asarray(hip_m) + thigh @ np.array([0.0, 0.0, -thigh_m]) + shank @ np.array(
        [0.0, 0.0, -shank_m])
    return ankle, shank @ rot_y(ankle_pitch) @ rot_x(ankle_roll)
