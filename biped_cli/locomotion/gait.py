"""The thesis gait: periodic joint-angle waypoints joined by piecewise cubic Hermite curves.

Source: thesis Appendix D (`bipedalparameters.m`), taken from the MathWorks
`msra-walking-robot` example (2019); see DIGEST §2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped_cli.errors import ConfigError


@dataclass(frozen=True)
class GaitPattern:
    """One gait cycle: waypoint times (s) and per-joint waypoint angles (deg)."""

    period_s: float
    times_s: tuple[float, ...]
    waypoints_deg: dict[str, tuple[float, ...]]

    def __post_init__(self) -> None:
        times = np.asarray(self.times_s, dtype=float)
        if times.ndim != 1 or times.size < 2:
            raise ConfigError("gait needs at least two waypoint times")
        if not np.all(np.diff(times) > 0):
            raise ConfigError("gait waypoint times must be strictly increasing")
        # Time wraps with mod(t, period), so the waypoints must span exactly [0, period].
        if times[0] != 0.0 or not np.isclose(times[-1], self.period_s):
            raise ConfigError(
                f"gait waypoint times must run from 0 to the period ({self.period_s} s)"
            )
        for joint, angles in self.waypoints_deg.items():
            if len(angles) != times.size:
                raise ConfigError(
                    f"gait joint {joint!r} has {len(angles)} waypoints, expected {times.size}"
                )

    @property
    def joints(self) -> tuple[str, ...]:
        """Joint names in declaration order."""
        return tuple(self.waypoints_deg)


_THESIS_PERIOD_S = 0.8

THESIS_GAIT = GaitPattern(
    period_s=_THESIS_PERIOD_S,
    times_s=tuple(float(t) for t in np.linspace(0.0, _THESIS_PERIOD_S, 7)),
    waypoints_deg={
        "hip": (-10.0, -7.5, -15.0, 10.0, 15.0, 10.0, -10.0),
        "knee": (10.0, -5.0, 2.5, -10.0, -10.0, 15.0, 10.0),
        "ankle": (-7.5, 10.0, 10.0, 5.0, 0.0, -10.0, -7.5),
    },
)


def _waypoints_deg(pattern: GaitPattern, joint: str) -> np.ndarray:
    """Waypoint angles (deg) of one joint, or a ConfigError naming the known joints."""
    try:
        return np.asarray(pattern.waypoints_deg[joint], dtype=float)
    except KeyError:
        known = ", ".join(pattern.joints)
        raise ConfigError(f"gait has no joint {joint!r}; known joints: {known}") from None


def slopes_deg_per_s(pattern: GaitPattern, joint: str) -> np.ndarray:
    """Hermite slope (deg/s) at each waypoint: mean of neighbouring secants, zero at the ends."""
    times_s = np.asarray(pattern.times_s, dtype=float)
    angles_deg = _waypoints_deg(pattern, joint)
    secants_deg_per_s = np.diff(angles_deg) / np.diff(times_s)
    slopes = np.zeros_like(angles_deg)
    slopes[1:-1] = 0.5 * (secants_deg_per_s[:-1] + secants_deg_per_s[1:])
    return slopes


def angle_deg(pattern: GaitPattern, joint: str, t_s: float | np.ndarray) -> float | np.ndarray:
    """Joint angle (deg) at time(s) t_s (s), wrapping time with mod(t, period)."""
    times_s = np.asarray(pattern.times_s, dtype=float)
    angles_deg = _waypoints_deg(pattern, joint)
    slopes = slopes_deg_per_s(pattern, joint)

    t = np.mod(np.asarray(t_s, dtype=float), pattern.period_s)
    # Clip so t == period (float round-off of mod) falls in the last segment, not past it.
    seg = np.clip(np.searchsorted(times_s, t, side="right") - 1, 0, times_s.size - 2)
    h_s = times_s[seg + 1] - times_s[seg]
    s = (t - times_s[seg]) / h_s

    s2 = s * s
    s3 = s2 * s
    h00 = 2 * s3 - 3 * s2 + 1
    h10 = s3 - 2 * s2 + s
    h01 = -2 * s3 + 3 * s2
    h11 = s3 - s2
    value = (
        h00 * angles_deg[seg]
        + h10 * h_s * slopes[seg]
        + h01 * angles_deg[seg + 1]
        + h11 * h_s * slopes[seg + 1]
    )
    return float(value) if value.ndim == 0 else value


def angles_deg(pattern: GaitPattern, t_s: float | np.ndarray) -> dict[str, float | np.ndarray]:
    """All joint angles (deg) at time(s) t_s (s), keyed by joint name."""
    return {joint: angle_deg(pattern, joint, t_s) for joint in pattern.joints}


def scaled(pattern: GaitPattern, period_s: float) -> GaitPattern:
    """The same gait at another period (s): every waypoint keeps its share of the cycle."""
    if not period_s > 0:
        raise ConfigError(f"gait period must be > 0 s, got {period_s}")
    k = period_s / pattern.period_s
    times = tuple(float(t) * k for t in pattern.times_s)
    return GaitPattern(period_s, times[:-1] + (period_s,), dict(pattern.waypoints_deg))
