"""Periodic piecewise cubics the walk tracks: value and rate at a time, in plain Python.

Both references of a walk are one of these per joint and leg: the thesis gait (cubic Hermite,
digest §2) and the strides built from the learned tables (shape-preserving monotone cubic,
``locomotion.trajectory``). They are evaluated every physics step, so the coefficients are
kept as Python floats and evaluated without numpy. Both are built here in numpy (no
scipy: importing ``scipy.interpolate`` cost the walk 0.65 s); the coefficients are those of
scipy's ``CubicHermiteSpline`` and ``PchipInterpolator``, operation for operation
(tests/test_curves.py compares them).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from biped_cli.locomotion.gait import GaitPattern, slopes_deg_per_s


@dataclass(frozen=True)
class PeriodicCubic:
    """A piecewise cubic over one period (s): breakpoints and (c3, c2, c1, c0) per piece."""

    period_s: float
    breaks_s: tuple[float, ...]
    coefs: tuple[tuple[float, float, float, float], ...]

    def _piece(self, t_s: float) -> tuple[float, tuple[float, float, float, float]]:
        t = t_s % self.period_s
        i = min(max(bisect.bisect_right(self.breaks_s, t) - 1, 0), len(self.coefs) - 1)
        return t - self.breaks_s[i], self.coefs[i]

    def value(self, t_s: float) -> float:
        """Angle (deg) at time t_s (s), time wrapping with the period."""
        d, (c3, c2, c1, c0) = self._piece(t_s)
        return ((c3 * d + c2) * d + c1) * d + c0

    def rate(self, t_s: float) -> float:
        """Angular rate (deg/s) at time t_s (s)."""
        d, (c3, c2, c1, _) = self._piece(t_s)
        return (3.0 * c3 * d + 2.0 * c2) * d + c1

    def value_rate(self, t_s: float) -> tuple[float, float]:
        """``value`` and ``rate`` at once (one piece lookup, ``_piece`` inlined: the walk
        asks six of these every physics step)."""
        t, breaks = t_s % self.period_s, self.breaks_s
        i = min(max(bisect.bisect_right(breaks, t) - 1, 0), len(self.coefs) - 1)
        d, (c3, c2, c1, c0) = t - breaks[i], self.coefs[i]
        return ((c3 * d + c2) * d + c1) * d + c0, (3.0 * c3 * d + 2.0 * c2) * d + c1


def hermite_pieces(x, y, dydx) -> np.ndarray:
    """(4, n-1) coefficients (c3, c2, c1, c0 per piece, local time from each knot) of the
    cubic Hermite through values ``y`` with slopes ``dydx`` at the increasing knots ``x``."""
    x, y, d = (np.asarray(a, dtype=float) for a in (x, y, dydx))
    dx = np.diff(x)
    slope = np.diff(y) / dx
    t = (d[:-1] + d[1:] - 2 * slope) / dx
    return np.stack((t / dx, (slope - d[:-1]) / dx - t, d[:-1], y[:-1]))


def _pchip_edge(h0, h1, m0, m1) -> float:
    """PCHIP's end slope: a one-sided three-point estimate, kept shape-preserving."""
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return d


def pchip_slopes(x, y) -> np.ndarray:
    """Fritsch-Carlson slopes at the knots: zero at a local extremum or flat secant, else
    the weighted harmonic mean of the neighbouring secants; three-point estimates at the
    ends."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    hk = x[1:] - x[:-1]
    mk = (y[1:] - y[:-1]) / hk
    if y.size == 2:
        return np.array([mk[0], mk[0]])
    smk = np.sign(mk)
    flat = (smk[1:] != smk[:-1]) | (mk[1:] == 0) | (mk[:-1] == 0)
    w1 = 2 * hk[1:] + hk[:-1]
    w2 = hk[1:] + 2 * hk[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        whmean = (w1 / mk[:-1] + w2 / mk[1:]) / (w1 + w2)
    dk = np.zeros_like(y)
    inner = dk[1:-1]
    inner[~flat] = 1.0 / whmean[~flat]
    dk[0] = _pchip_edge(hk[0], hk[1], mk[0], mk[1])
    dk[-1] = _pchip_edge(hk[-1], hk[-2], mk[-1], mk[-2])
    return dk


def _periodic(x, c: np.ndarray, period_s: float, lo: float = 0.0) -> PeriodicCubic:
    """Keep the pieces (knots ``x``, coefficients ``c``) that cover [lo, lo + period)."""
    x = np.asarray(x, dtype=float)
    keep = [i for i in range(x.size - 1) if x[i] >= lo - 1e-12 and x[i] < lo + period_s - 1e-12]
    first = keep[0]
    if x[first] > lo + 1e-12:  # the piece straddling lo starts earlier: include it
        first -= 1
        keep.insert(0, first)
    breaks = tuple(float(x[i]) - lo for i in keep)
    coefs = tuple(tuple(float(v) for v in c[:, i]) for i in keep)
    return PeriodicCubic(period_s, breaks, coefs)


def hermite_curve(pattern: GaitPattern, joint: str) -> PeriodicCubic:
    """One joint of the thesis gait: cubic Hermite through its waypoints (digest §2)."""
    times = np.asarray(pattern.times_s, dtype=float)
    values = np.asarray(pattern.waypoints_deg[joint], dtype=float)
    c = hermite_pieces(times, values, slopes_deg_per_s(pattern, joint))
    return _periodic(times, c, pattern.period_s)


def monotone_curve(knots_s, knots_deg, period_s: float) -> PeriodicCubic:
    """Knots over one period [0, T] joined by a periodic PCHIP (Fritsch-Carlson).

    PCHIP never overshoots between knots, so a segment of grid states that only rises stays
    between the grid angles it visits. The knots are repeated one period either side so the
    curve joins smoothly across the wrap.
    """
    t = np.asarray(knots_s, dtype=float)
    v = np.asarray(knots_deg, dtype=float)
    tt = np.concatenate([t[:-1] - period_s, t[:-1], t + period_s])
    vv = np.concatenate([v[:-1], v[:-1], v])
    return _periodic(tt, hermite_pieces(tt, vv, pchip_slopes(tt, vv)), period_s)


@dataclass(frozen=True)
class Reference:
    """What a walk tracks: per leg and joint (hip, knee, ankle; gait convention, deg) one
    periodic curve; the left leg's cycle starts at phase 0, the right's half a period later."""

    period_s: float
    curves: dict[str, dict[str, PeriodicCubic]]

    def offset_s(self, leg: str) -> float:
        """Where in its own cycle a leg is at pattern phase 0 (s)."""
        return 0.0 if leg == "left" else 0.5 * self.period_s

    def angles(self, leg: str, phase_s: float) -> dict[str, float]:
        """Joint angles (deg) of ``leg`` at pattern phase ``phase_s``."""
        t = phase_s + self.offset_s(leg)
        return {j: c.value(t) for j, c in self.curves[leg].items()}

    def rates(self, leg: str, phase_s: float) -> dict[str, float]:
        """Joint rates (deg/s) of ``leg`` at pattern phase ``phase_s``."""
        t = phase_s + self.offset_s(leg)
        return {j: c.rate(t) for j, c in self.curves[leg].items()}

    def angles_rates(self, leg: str, phase_s: float) -> tuple[dict, dict]:
        """``angles`` and ``rates`` of ``leg`` at once (the walk asks both every step)."""
        t = phase_s + self.offset_s(leg)
        angles, rates = {}, {}
        for j, c in self.curves[leg].items():
            angles[j], rates[j] = c.value_rate(t)
        return angles, rates


def gait_reference(pattern: GaitPattern) -> Reference:
    """The continuous thesis gait for both legs (the ablation of the table strides)."""
    curves = {j: hermite_curve(pattern, j) for j in pattern.joints}
    return Reference(pattern.period_s, {"left": dict(curves), "right": dict(curves)})
