"""The walk's cubics, built in numpy, against scipy's CubicHermiteSpline and PCHIP (the
curves they replaced): the same values and rates to 1e-12 (relative for the steep rates),
over a period and across the wrap."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from biped_cli.locomotion.curves import hermite_curve, monotone_curve, pchip_slopes
from biped_cli.locomotion.gait import THESIS_GAIT, scaled, slopes_deg_per_s

TIMES = np.linspace(-0.3, 2.7, 601)


def _check(curve, pp, period_s: float, lo: float = 0.0) -> None:
    for t in TIMES:
        local = lo + (t % period_s)
        assert curve.value(t) == pytest.approx(float(pp(local)), rel=1e-12, abs=1e-12)
        assert curve.rate(t) == pytest.approx(float(pp(local, 1)), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_the_thesis_gait_is_scipys_cubic_hermite(joint):
    pattern = scaled(THESIS_GAIT, 1.2)
    times = np.asarray(pattern.times_s, float)
    values = np.asarray(pattern.waypoints_deg[joint], float)
    pp = CubicHermiteSpline(times, values, slopes_deg_per_s(pattern, joint))
    _check(hermite_curve(pattern, joint), pp, pattern.period_s)


def _knots(seed: int, n: int, period: float):
    rng = np.random.default_rng(seed)
    t = np.sort(np.concatenate([[0.0, period], rng.uniform(0.0, period, n - 2)]))
    v = np.round(rng.normal(0.0, 10.0, n) / 4.5) * 4.5  # grid angles: flat runs and extrema
    v[-1] = v[0]
    return t, v


@pytest.mark.parametrize("seed", range(6))
def test_the_periodic_pchip_is_scipys(seed):
    period = 1.2
    t, v = _knots(seed, 9, period)
    tt = np.concatenate([t[:-1] - period, t[:-1], t + period])
    vv = np.concatenate([v[:-1], v[:-1], v])
    pp = PchipInterpolator(tt, vv)
    np.testing.assert_allclose(pchip_slopes(tt, vv), pp.derivative()(tt), atol=1e-12)
    _check(monotone_curve(t, v, period), pp, period)


def test_pchip_of_two_knots_is_the_secant():
    np.testing.assert_array_equal(pchip_slopes([0.0, 2.0], [1.0, 5.0]), [2.0, 2.0])
