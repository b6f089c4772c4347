"""The walker's own kinematic model of its body: where its centre of mass is for given joint
angles, relative to the torso.

The free walker moves its pelvis so that the *model's* CoM follows the pattern. The offset
from pelvis to CoM must come from this model at the commanded angles, not from the simulated
state: fed back from the simulation, the offset would chase the body's own lag and drift.
Pure numbers over the ``MassLayout`` read once from the model.
"""

from __future__ import annotations

import numpy as np

from biped_cli.locomotion.legik import rot_x, rot_y, rot_z
from biped_cli.sim.freeworld import MassLayout


class BodyModel:
    """Whole-body CoM (torso frame) from both legs' right-handed IK angles."""

    def __init__(self, layout: MassLayout, thigh_m: float, shank_m: float) -> None:
        self.layout, self.thigh_m, self.shank_m = layout, thigh_m, shank_m
        self.total_kg = layout.torso_kg + sum(m for leg in layout.legs.values() for _, m, _ in leg)
        # per leg and frame: the mass riding on it and its first moment in that frame
        self._lumps = {side: {f: (sum(m for g, m, _ in leg if g == f),
                                  sum((m * c for g, m, c in leg if g == f), np.zeros(3)))
                              for f in ("hip", "thigh", "shank", "foot")}
                       for side, leg in layout.legs.items()}

    def frames(self, side: str, q: tuple[float, ...]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Origin (torso frame, m) and rotation of each leg frame: hip, thigh, shank, foot."""
        yaw, roll, pitch, knee, ankle_pitch, ankle_roll = q
        hip = self.layout.hip_offset_m[side]
        r_hip = rot_z(yaw) @ rot_x(roll)
        r_thigh = r_hip @ rot_y(pitch)
        r_shank = r_thigh @ rot_y(knee)
        knee_p = hip + r_thigh @ np.array([0.0, 0.0, -self.thigh_m])
        ankle_p = knee_p + r_shank @ np.array([0.0, 0.0, -self.shank_m])
        return {"hip": (hip, r_hip), "thigh": (hip, r_thigh), "shank": (knee_p, r_shank),
                "foot": (ankle_p, r_shank @ rot_y(ankle_pitch) @ rot_x(ankle_roll))}

    def com(self, legs: dict[str, tuple[float, ...]]) -> np.ndarray:
        """The CoM (m, torso frame) with the legs at these angles."""
        moment = self.layout.torso_kg * self.layout.torso_com_m
        for side, q in legs.items():
            lumps = self._lumps[side]
            for frame, (origin, rot) in self.frames(side, q).items():
                mass, first = lumps[frame]
                moment = moment + mass * origin + rot @ first
        return moment / self.total_kg
