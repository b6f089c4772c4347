"""The walking fall test: when a walk has fallen (checked every physics step).

A walk has fallen when any robot link other than the two feet touches the ground (a knee,
a shank, the torso ...), when the torso origin sinks below ``walk.fall_min_torso_z_m`` (0.96 m
standing), or when the torso pitches beyond ``walk.fall_max_pitch_deg``. A fall ends the walk
for good: it is never restored or retried.
"""

from __future__ import annotations

import math


def fall_reason(other_link: str | None, torso_z_m: float, pitch_rad: float,
                min_z_m: float, max_pitch_deg: float) -> str | None:
    """Why the walk has fallen now, or None.

    Not ``sim.stability.is_stable``: that is the learning stance's ZMP-margin criterion; this
    is the walk's after-the-fact test (a link down, the torso low or pitched), with a reason."""
    if torso_z_m < min_z_m:
        return f"torso origin at {torso_z_m:.2f} m"
    if abs(math.degrees(pitch_rad)) > max_pitch_deg:
        return f"torso pitch {math.degrees(pitch_rad):.0f} deg"
    return None if other_link is None else f"{other_link} on the ground"
