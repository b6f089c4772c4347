"""Sagittal leg kinematics of the walk: gait angles to URDF targets, leg FK, the stop stance.

Gait convention (digest §2) vs the URDF: hip pitch and ankle pitch turn the other way
(their URDF axes are -y), and the knee cannot bend backwards (URDF limit 0), so
``urdf = (-hip, max(0, knee), -ankle)``.

A leg's sagittal pose is keyed by the model's joint names (``sim.model.PITCH_JOINTS``:
``hip_pitch``, ``knee_pitch``, ``ankle_pitch``), never by position; ``joints`` names them
for one side (``left_hip_pitch`` ...), as the world's motors and encoders do.
"""

from __future__ import annotations

import math

from biped_cli.sim.model import OTHER, PITCH_JOINTS
from biped_cli.sim.walkworld import LegGeometry

HIP, KNEE, ANKLE = PITCH_JOINTS
Leg = dict[str, float]  # URDF pitch angles (rad) of one leg by joint name (HIP, KNEE, ANKLE)


def leg(hip: float, knee: float, ankle: float) -> Leg:
    """A leg's pitch angles (rad, URDF convention) keyed by joint name."""
    return {HIP: hip, KNEE: knee, ANKLE: ankle}


def joints(side: str, pose: Leg) -> dict[str, float]:
    """One leg's angles by URDF joint name (``left_hip_pitch`` ...)."""
    return {f"{side}_{j}": v for j, v in pose.items()}


def gait_to_urdf(deg: dict[str, float]) -> Leg:
    """Gait-convention angles (deg) to URDF pitch targets (rad)."""
    return leg(math.radians(-deg["hip"]), math.radians(max(0.0, deg["knee"])),
               math.radians(-deg["ankle"]))


def gait_rates_to_urdf(deg: dict[str, float], rate: dict[str, float], amp: float) -> Leg:
    """Gait-convention rates (deg/s) to URDF rates (rad/s); the clipped knee has none."""
    knee = rate["knee"] if deg["knee"] > 0 else 0.0
    return leg(*(math.radians(amp * v) for v in (-rate["hip"], knee, -rate["ankle"])))


def ankle_x(geo: LegGeometry, pitch: float, pose: Leg) -> float:
    """Ankle x (m) relative to the hip, from the torso pitch (rad, + forward) and encoders.

    Each angle turns about -y, so a segment's downward axis points along (sin a, -cos a).
    """
    thigh = pose[HIP] - pitch
    shank = thigh - pose[KNEE]
    return geo.thigh_m * math.sin(thigh) + geo.shank_m * math.sin(shank)


def ankle_below_hip(geo: LegGeometry, pitch: float, pose: Leg) -> float:
    """Height (m) of the hip above the ankle, from the torso pitch and encoders."""
    thigh = pose[HIP] - pitch
    shank = thigh - pose[KNEE]
    return geo.thigh_m * math.cos(thigh) + geo.shank_m * math.cos(shank)


def split_stance(geo: LegGeometry, leading: str, dx_m: float) -> dict[str, Leg]:
    """Standing on both feet where they landed, ``dx_m`` apart (ankle to ankle, ``leading``
    ahead): straight legs, soles flat, torso upright midway between the ankles."""
    h = math.asin(min(0.5, max(0.0, dx_m) / (2.0 * (geo.thigh_m + geo.shank_m))))
    trailing = OTHER[leading]
    return {leading: leg(h, 0.0, -h), trailing: leg(-h, 0.0, h)}


def smoothstep(x: float) -> float:
    """0 below 0, 1 above 1, 3x^2 - 2x^3 between."""
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)
