"""The schema of a walk's run.json as the report reads it: types, ranges and consistency.

``biped report`` reads walk folders it did not write, so a record is used only when every key
the chapter-8 section reads has its type and a possible value (a finite number in range, a
known outcome), and when its outcome agrees with its gap, stop band and ball: a ``reached``
walk stopped inside its band before an untouched ball, a ``missed`` one did not. The stop band
is held to the range ``walk.stop_band_m`` has in the configuration. ``problem`` names the
first fault, so the report skips the folder with one warning line and counts it.
"""

from __future__ import annotations

import dataclasses
import math

from biped_cli.config.limits import MAX_BALL_M
from biped_cli.config.names import MAX_SEED
from biped_cli.config.walk import GUIDES, TRAJECTORIES, WalkConfig

OUTCOMES = ("reached", "fell", "missed", "ball_lost", "unreachable")
#: a ball moved more than this (m) before the stop was pushed: locomotion.protocol.MOVED_M,
#: repeated so the report never imports the simulator (a test keeps the two equal)
MOVED_M = 0.01
MAX_LOOKS = 100_000
_BAND = next(f.metadata["range"] for f in dataclasses.fields(WalkConfig)
             if f.name == "stop_band_m")

FREE = "free walker"  # the trajectory of a free walk (walk.robot biped12)
# key: (lowest, highest) of a number every walked record has
_WALKED = {
    "stop_gap_m": (-MAX_BALL_M, MAX_BALL_M),
    "distance_walked_m": (-MAX_BALL_M, MAX_BALL_M),
    "speed_mps": (-10.0, 10.0),
    "tracking_rms_deg": (0.0, 360.0),
    "reference_jerk_deg_s3": (0.0, 1e12),
    "ball_moved_m": (0.0, MAX_BALL_M),
}
# a free walk has no reference trajectory to track; it has a heading to end on
_FREE_WALKED = {**{k: v for k, v in _WALKED.items()
                   if k not in ("tracking_rms_deg", "reference_jerk_deg_s3")},
                "heading_error_deg": (-180.0, 180.0)}


def _number(v: object) -> float | None:
    """``v`` as a finite float, or None when it is not a finite number (bools are not)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    try:
        f = float(v)
    except OverflowError:  # an integer of hundreds of digits
        return None
    return f if math.isfinite(f) else None


def _whole(v: object, lo: int, hi: int) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi


def _pair(v: object) -> tuple[float, float] | None:
    if not (isinstance(v, list) and len(v) == 2):
        return None
    a, b = (_number(x) for x in v)
    return None if a is None or b is None else (a, b)


def _head(info: dict) -> str | None:
    """Faults of the keys every walk record has."""
    free = info.get("robot") == "biped12"
    choices = {"outcome": OUTCOMES, "trajectory": (FREE,) if free else TRAJECTORIES,
               "guide": ("none",) if free else GUIDES}
    for key, allowed in choices.items():
        if info.get(key) not in allowed:
            return f"{key!r} is {info.get(key)!r}, not one of {', '.join(allowed)}"
    if not _whole(info.get("seed"), 0, MAX_SEED):
        return f"'seed' is not a whole number in 0..{MAX_SEED}"
    band = _pair(info.get("stop_band_m"))
    if band is None or not (_BAND.holds(band[0]) and _BAND.holds(band[1]) and band[0] < band[1]):
        return f"'stop_band_m' is not two numbers, low < high, in {_BAND.text(False)}"
    xy = _pair(info.get("ball_xy_m"))
    if xy is None or math.hypot(*xy) > MAX_BALL_M:
        return f"'ball_xy_m' is not two numbers within {MAX_BALL_M:g} m"
    if not _whole(info.get("steps", 0), 0, 1_000_000):
        return "'steps' is not a whole number >= 0"
    return None


def _walked(info: dict) -> str | None:
    """Faults of the figures a walk that took steps has."""
    for key, (lo, hi) in (_FREE_WALKED if info.get("robot") == "biped12" else _WALKED).items():
        v = _number(info.get(key))
        if v is None or not lo <= v <= hi:
            return f"{key!r} is not a finite number in [{lo:g}, {hi:g}]"
    if not _whole(info.get("falls"), 0, 1_000_000):
        return "'falls' is not a whole number >= 0"
    if not isinstance(info.get("ball_touched", False), bool):
        return "'ball_touched' is not true or false"
    looks = info.get("looks", [])
    if not (isinstance(looks, list) and len(looks) <= MAX_LOOKS
            and all(isinstance(k, dict) and isinstance(k.get("found"), bool) for k in looks)):
        return "'looks' is not a list of looks, each found true or false"
    return None


def _consistent(info: dict) -> str | None:
    """An outcome that its own gap, band and ball contradict."""
    (lo, hi), gap = info["stop_band_m"], info["stop_gap_m"]
    stopped_well = lo <= gap <= hi and info["ball_moved_m"] <= MOVED_M
    if info["outcome"] == "reached" and not stopped_well:
        return (f"'reached' with a stop gap of {gap:g} m (band {lo:g}-{hi:g} m) or a ball "
                f"moved {info['ball_moved_m']:g} m")
    if info["outcome"] == "missed" and stopped_well:
        return f"'missed' with a stop gap of {gap:g} m inside the band and an untouched ball"
    return None


_APPROACH_NUMBERS = {"stop_aim_m": (0.0, 1.0), "approach_bin_m": (1e-3, 1.0),
                     "approach_start_m": (0.0, 10.0), "approach_reward_rate": (0.0, 100.0),
                     "approach_learning_s": (0.0, 1e7)}
MAX_DECISIONS = 10_000


def _numbers(v: object, most: int) -> bool:
    return isinstance(v, list) and len(v) <= most and all(_number(x) is not None for x in v)


def _approach(info: dict) -> str | None:
    """Faults of the keys the approach section reads (issue 17), where a walk has them."""
    if info.get("approach") not in (None, "rule", "learned", "reused", "none"):
        return f"'approach' is {info.get('approach')!r}, not rule, learned or reused"
    for key, (lo, hi) in _APPROACH_NUMBERS.items():
        v = info.get(key, lo)
        if _number(v) is None or not lo <= v <= hi:
            return f"{key!r} is not a finite number in [{lo:g}, {hi:g}]"
    if not _whole(info.get("approach_episodes", 1), 1, 1_000_000):
        return "'approach_episodes' is not a whole number >= 1"
    for key in ("approach_remaining_m", "approach_steps_m"):
        if not _numbers(info.get(key, []), MAX_DECISIONS):
            return f"{key!r} is not a list of numbers"
    ds = info.get("approach_decisions", [])
    if not (isinstance(ds, list) and len(ds) <= MAX_DECISIONS and all(
            isinstance(d, dict) and _number(d.get("remaining_m")) is not None
            and isinstance(d.get("action"), str) for d in ds)):
        return "'approach_decisions' is not a list of decisions (remaining_m, action)"
    return None


def problem(info: dict) -> str | None:
    """What is wrong with a walk's run.json for the report, None when it is usable."""
    why = _head(info) or _approach(info)
    if why is not None or not (info.get("steps") or info["outcome"] in ("reached", "missed")):
        return why  # a walk that never walked is only counted
    return _walked(info) or _consistent(info)
