"""Figures of one walk that compare trajectories: speed, tracking error and jerk.

* speed: distance walked over the time spent walking (from the first step to the stop);
* tracking error: RMS of commanded minus measured pitch angles while walking (deg);
* reference jerk: RMS third derivative of the reference pattern over one period (deg/s^3),
  a property of the trajectory itself (tables or gait), free of the feedback terms.
"""

from __future__ import annotations

import numpy as np

from biped_cli.locomotion.curves import Reference
from biped_cli.locomotion.records import STAGES, WalkResult
from biped_cli.sim.model import SIDES

PITCH = ("hip_pitch", "knee_pitch", "ankle_pitch")


def walking_mask(result: WalkResult) -> np.ndarray:
    """Ticks of the walking stage."""
    return result.ticks["stage"] == STAGES["walk"]


def speed_mps(result: WalkResult) -> float:
    """Distance walked per second of walking (m/s)."""
    t = result.ticks["t_s"][walking_mask(result)]
    span = float(t[-1] - t[0]) if t.size > 1 else 0.0
    return result.distance_walked_m / span if span > 0 else 0.0


def tracking_rms_deg(result: WalkResult) -> float:
    """RMS of commanded minus measured pitch joint angles while walking (deg)."""
    m = walking_mask(result)
    if not m.any():
        return float("nan")
    err = [result.ticks[f"cmd_{s}_{j}_deg"][m] - result.ticks[f"q_{s}_{j}_deg"][m]
           for s in SIDES for j in PITCH]
    return float(np.sqrt(np.mean(np.square(err))))


def reference_jerk(ref: Reference, samples: int = 2000) -> float:
    """RMS jerk (deg/s^3) of the left leg's reference over one period, all three joints."""
    dt = ref.period_s / samples
    t = np.arange(samples) * dt
    total = []
    for joint in ("hip", "knee", "ankle"):
        rate = np.array([ref.rates("left", x)[joint] for x in t])
        # periodic second difference of the rate: the third derivative of the angle
        jerk = (np.roll(rate, -1) - 2 * rate + np.roll(rate, 1)) / dt**2
        total.append(jerk)
    return float(np.sqrt(np.mean(np.square(total))))


def summary(result: WalkResult, ref: Reference) -> dict:
    """The comparison figures of a walk, for run.json."""
    return {"speed_mps": speed_mps(result), "tracking_rms_deg": tracking_rms_deg(result),
            "reference_jerk_deg_s3": reference_jerk(ref)}
