"""Stability geometry against hand-checked values (pure numpy, no simulator)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped_cli.sim import stability
from biped_cli.sim.stability import (
    center_of_pressure,
    convex_hull,
    is_stable,
    sagittal_margin,
    signed_distance,
)

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def test_center_of_pressure_is_the_force_weighted_mean():
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    forces = np.array([1.0, 3.0, 0.0])
    np.testing.assert_allclose(center_of_pressure(pts, forces), [0.75, 0.0])


def test_center_of_pressure_without_load_is_none():
    assert center_of_pressure(np.zeros((0, 3)), np.zeros(0)) is None
    assert center_of_pressure(np.zeros((2, 3)), np.zeros(2)) is None


def test_convex_hull_drops_interior_and_collinear_points_counter_clockwise():
    pts = np.vstack([SQUARE, [[0.5, 0.5], [0.5, 0.0], [1.0, 1.0]]])
    hull = convex_hull(pts)
    assert len(hull) == 4
    assert {tuple(p) for p in hull} == {tuple(p) for p in SQUARE}
    x, y = hull[:, 0], hull[:, 1]
    area2 = np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area2 == pytest.approx(2.0)  # positive: counter-clockwise


@pytest.mark.parametrize(
    ("point", "expected"),
    [((0.5, 0.5), 0.5), ((0.9, 0.5), 0.1), ((2.0, 0.5), -1.0), ((1.0, 0.3), 0.0),
     ((2.0, 2.0), -math.sqrt(2.0))],
)
def test_signed_distance_to_the_unit_square(point, expected):
    assert signed_distance(point, SQUARE) == pytest.approx(expected)


def test_degenerate_polygons_have_no_inside():
    assert signed_distance((0.5, 0.0), np.array([[0.0, 0.0], [1.0, 0.0]])) == pytest.approx(0.0)
    assert signed_distance((0.5, 1.0), np.array([[0.0, 0.0], [1.0, 0.0]])) == pytest.approx(-1.0)
    assert signed_distance((3.0, 4.0), np.array([[0.0, 0.0]])) == pytest.approx(-5.0)
    assert signed_distance((0.0, 0.0), np.zeros((0, 2))) == float("-inf")


def test_sagittal_margin_uses_the_fore_aft_extent_only():
    assert sagittal_margin((0.25, 7.0), SQUARE) == pytest.approx(0.25)
    assert sagittal_margin((1.5, 0.5), SQUARE) == pytest.approx(-0.5)
    assert sagittal_margin((0.5, 0.5), np.zeros((0, 2))) == float("-inf")


@pytest.mark.parametrize(
    ("margin", "tilt", "height", "stable"),
    [(0.02, 1.0, 0.9, True), (0.005, 1.0, 0.9, False), (0.02, 16.0, 0.9, False),
     (0.02, 1.0, 0.5, False), (float("-inf"), 0.0, 0.9, False), (0.02, -14.0, 0.9, True)],
)
def test_is_stable_needs_margin_upright_and_height(margin, tilt, height, stable):
    kw = dict(min_margin_m=0.01, max_tilt_deg=15.0, min_height_m=0.75)
    assert is_stable(margin, tilt, height, **kw) is stable


def test_the_sole_polygon_is_the_hull_of_the_soles_rectangles():
    """Two flat soles side by side: their 8 corners, the hull of both rectangles."""
    flat = np.eye(3)
    soles = [(np.array([0.0, 0.1, 0.1]), flat), (np.array([0.2, -0.1, 0.1]), flat)]
    hull = stability.sole_polygon(soles, 0.15, 0.09, 0.045, below_m=0.1)
    assert len(hull) == 6  # two inner corners fall inside
    assert hull[:, 0].min() == pytest.approx(-0.09) and hull[:, 0].max() == pytest.approx(0.35)
    assert hull[:, 1].min() == pytest.approx(-0.145) and hull[:, 1].max() == pytest.approx(0.145)
    pitched = np.array([[np.cos(0.1), 0, np.sin(0.1)], [0, 1, 0], [-np.sin(0.1), 0, np.cos(0.1)]])
    one = stability.sole_polygon([(np.zeros(3), pitched)], 0.15, 0.09, 0.045, below_m=0.1)
    # a pitched sole's rectangle, seen from above: its bottom corners, turned
    assert one[:, 0].max() == pytest.approx(0.15 * np.cos(0.1) - 0.1 * np.sin(0.1))
    assert len(stability.sole_polygon([], 0.15, 0.09, 0.045)) == 0


def test_the_guided_walks_margin_is_against_the_soles_not_the_contacts():
    """A ZMP on the foremost contact point has no margin against the contacts; against the
    sole in contact (heel at 0, toe at 0.24 m) it is 0.05 m inside."""
    from biped_cli.sim.walkworld import FootLoads

    hull = stability.sole_polygon([(np.array([0.09, 0.0, 0.1]), np.eye(3))], 0.15, 0.09,
                                  0.045, below_m=0.1)
    loads = FootLoads({"left": 100.0, "right": 0.0}, {"left": 5.0, "right": 0.0},
                      {"left": [0.0, 0.05], "right": []}, None, hull)
    assert loads.zmp_x() == pytest.approx(0.05)
    assert loads.zmp_margin() == pytest.approx(0.05)
    assert FootLoads({"left": 0.0, "right": 0.0}, {"left": 0.0, "right": 0.0},
                     {"left": [], "right": []}, None).zmp_margin() == float("-inf")


def test_a_walks_margins_at_once_are_each_steps_margin_against_the_soles_hull():
    """``soles.sagittal_margins`` over many steps gives, float for float, what each step's
    support polygon (the convex hull of its sole rectangles, taken back one time step)
    gives; -inf without a ZMP or a loaded sole."""
    from biped_cli.sim import soles

    rng = np.random.default_rng(3)
    box = soles.SoleBox(0.15, 0.09, 0.045, 0.1, 1 / 240)

    def state():
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        x, y, z, w = quat
        rot = [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
               2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
               2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]
        return (tuple(rng.normal(size=3)), rot, tuple(rng.normal(size=3) * 0.1),
                tuple(rng.normal(size=3)))

    steps = [tuple(state() for _ in range(n)) for n in rng.integers(0, 3, 300)]
    zmps = [None if k % 7 == 0 else float(rng.normal()) for k in range(len(steps))]
    got = soles.sagittal_margins(zmps, steps, box)
    for zmp, sts, margin in zip(zmps, steps, got):
        if zmp is None or not sts:
            assert margin == float("-inf")
            continue
        polygon = []
        for pos, rot, vel, ang in sts:  # the sole taken back one step, by hand
            back = -box.dt_s * np.array(ang)
            undo = np.array([[0.0, -back[2], back[1]], [back[2], 0.0, -back[0]],
                             [-back[1], back[0], 0.0]])
            r = np.reshape(rot, (3, 3))
            polygon.append((np.array(pos) - box.dt_s * np.array(vel), r + undo @ r))
        hull = stability.sole_polygon(polygon, box.toe_m, box.heel_m, box.half_width_m,
                                      box.below_m)
        assert margin == stability.sagittal_margin((zmp, 0.0), hull)
