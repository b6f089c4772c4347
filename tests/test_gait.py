"""Thesis gait (DIGEST §2): hand-checked Hermite values, end slopes, wrap, continuity, plot."""

from __future__ import annotations

import numpy as np
import pytest

from biped_cli.errors import ConfigError
from biped_cli.locomotion.gait import THESIS_GAIT, angle_deg, angles_deg, slopes_deg_per_s
from biped_cli.outputs.gait_plot import plot_gait

JOINTS = ("hip", "knee", "ankle")
PERIOD_S = 0.8
# Segment length h = 0.8 / 6 = 2/15 s, so 1/h = 7.5 per second and h/8 = 1/60 s.
H_S = 0.8 / 6

# Slopes by hand: secant_k = (p[k+1] - p[k]) * 7.5; inner m_k = (secant_{k-1} + secant_k) / 2.
# hip   p = -10, -7.5, -15, 10, 15, 10, -10
#   differences 2.5, -7.5, 25, 5, -5, -20 -> secants 18.75, -56.25, 187.5, 37.5, -37.5, -150
#   m1 = (18.75 - 56.25)/2 = -18.75    m2 = (-56.25 + 187.5)/2 = 65.625
#   m3 = (187.5 + 37.5)/2 = 112.5      m4 = (37.5 - 37.5)/2 = 0    m5 = (-37.5 - 150)/2 = -93.75
# knee  p = 10, -5, 2.5, -10, -10, 15, 10
#   differences -15, 7.5, -12.5, 0, 25, -5 -> secants -112.5, 56.25, -93.75, 0, 187.5, -37.5
#   m1 = (-112.5 + 56.25)/2 = -28.125  m2 = (56.25 - 93.75)/2 = -18.75
#   m3 = (-93.75 + 0)/2 = -46.875      m4 = (0 + 187.5)/2 = 93.75  m5 = (187.5 - 37.5)/2 = 75
# ankle p = -7.5, 10, 10, 5, 0, -10, -7.5
#   differences 17.5, 0, -5, -5, -10, 2.5 -> secants 131.25, 0, -37.5, -37.5, -75, 18.75
#   m1 = (131.25 + 0)/2 = 65.625       m2 = (0 - 37.5)/2 = -18.75
#   m3 = (-37.5 - 37.5)/2 = -37.5      m4 = (-37.5 - 75)/2 = -56.25  m5 = (-75 + 18.75)/2 = -28.125
HAND_SLOPES_DEG_PER_S = {
    "hip": [0.0, -18.75, 65.625, 112.5, 0.0, -93.75, 0.0],
    "knee": [0.0, -28.125, -18.75, -46.875, 93.75, 75.0, 0.0],
    "ankle": [0.0, 65.625, -18.75, -37.5, -56.25, -28.125, 0.0],
}


@pytest.mark.parametrize("joint", JOINTS)
def test_slopes_match_hand_values(joint):
    assert slopes_deg_per_s(THESIS_GAIT, joint) == pytest.approx(HAND_SLOPES_DEG_PER_S[joint])


@pytest.mark.parametrize("joint", JOINTS)
def test_end_slopes_are_zero(joint):
    slopes = slopes_deg_per_s(THESIS_GAIT, joint)
    assert slopes[0] == 0.0
    assert slopes[-1] == 0.0
    # The curve itself is flat at both ends: one-sided differences vanish to O(eps).
    eps_s = 1e-6
    right = (angle_deg(THESIS_GAIT, joint, eps_s) - angle_deg(THESIS_GAIT, joint, 0.0)) / eps_s
    last = THESIS_GAIT.waypoints_deg[joint][-1]
    left = (last - angle_deg(THESIS_GAIT, joint, PERIOD_S - eps_s)) / eps_s
    assert right == pytest.approx(0.0, abs=1e-2)
    assert left == pytest.approx(0.0, abs=1e-2)


@pytest.mark.parametrize("joint", JOINTS)
def test_waypoints_are_hit_exactly(joint):
    expected = THESIS_GAIT.waypoints_deg[joint]
    # t = 0.8 wraps to t = 0, whose waypoint equals the last one for every thesis joint.
    got = angle_deg(THESIS_GAIT, joint, np.array(THESIS_GAIT.times_s))
    assert got[:-1] == pytest.approx(expected[:-1], abs=1e-12)
    assert got[-1] == pytest.approx(expected[0], abs=1e-12)
    assert expected[0] == expected[-1]


# Midpoint of segment k: (p_k + p_{k+1})/2 + (m_k - m_{k+1}) * h/8, with h/8 = 1/60 s.
MIDPOINTS_DEG = [
    # hip
    ("hip", 0, -8.4375),  # (-10 - 7.5)/2 + (0 + 18.75)/60 = -8.75 + 0.3125
    ("hip", 1, -12.65625),  # (-7.5 - 15)/2 + (-18.75 - 65.625)/60 = -11.25 - 1.40625
    ("hip", 2, -3.28125),  # (-15 + 10)/2 + (65.625 - 112.5)/60 = -2.5 - 0.78125
    ("hip", 3, 14.375),  # (10 + 15)/2 + (112.5 - 0)/60 = 12.5 + 1.875
    ("hip", 4, 14.0625),  # (15 + 10)/2 + (0 + 93.75)/60 = 12.5 + 1.5625
    ("hip", 5, -1.5625),  # (10 - 10)/2 + (-93.75 - 0)/60 = 0 - 1.5625
    # knee
    ("knee", 0, 2.96875),  # (10 - 5)/2 + (0 + 28.125)/60 = 2.5 + 0.46875
    ("knee", 1, -1.40625),  # (-5 + 2.5)/2 + (-28.125 + 18.75)/60 = -1.25 - 0.15625
    ("knee", 2, -3.28125),  # (2.5 - 10)/2 + (-18.75 + 46.875)/60 = -3.75 + 0.46875
    ("knee", 3, -12.34375),  # (-10 - 10)/2 + (-46.875 - 93.75)/60 = -10 - 2.34375
    ("knee", 4, 2.8125),  # (-10 + 15)/2 + (93.75 - 75)/60 = 2.5 + 0.3125
    ("knee", 5, 13.75),  # (15 + 10)/2 + (75 - 0)/60 = 12.5 + 1.25
    # ankle
    ("ankle", 0, 0.15625),  # (-7.5 + 10)/2 + (0 - 65.625)/60 = 1.25 - 1.09375
    ("ankle", 1, 11.40625),  # (10 + 10)/2 + (65.625 + 18.75)/60 = 10 + 1.40625
    ("ankle", 2, 7.8125),  # (10 + 5)/2 + (-18.75 + 37.5)/60 = 7.5 + 0.3125
    ("ankle", 3, 2.8125),  # (5 + 0)/2 + (-37.5 + 56.25)/60 = 2.5 + 0.3125
    ("ankle", 4, -5.46875),  # (0 - 10)/2 + (-56.25 + 28.125)/60 = -5 - 0.46875
    ("ankle", 5, -9.21875),  # (-10 - 7.5)/2 + (-28.125 - 0)/60 = -8.75 - 0.46875
]


@pytest.mark.parametrize(("joint", "segment", "expected_deg"), MIDPOINTS_DEG)
def test_segment_midpoints_match_hand_values(joint, segment, expected_deg):
    t_mid_s = (segment + 0.5) * H_S
    assert angle_deg(THESIS_GAIT, joint, t_mid_s) == pytest.approx(expected_deg, abs=1e-9)


def test_quarter_point_of_first_hip_segment():
    # s = 1/4: h00 = 2/64 - 3/16 + 1 = 0.84375, h01 = 0.15625,
    #          h10 = 1/64 - 2/16 + 1/4 = 0.140625, h11 = 1/64 - 1/16 = -0.046875.
    # value = 0.84375*(-10) + 0.15625*(-7.5) + h*(0.140625*0 + (-0.046875)*(-18.75))
    #       = -8.4375 - 1.171875 + (2/15)*0.87890625 = -9.609375 + 0.1171875 = -9.4921875
    assert angle_deg(THESIS_GAIT, "hip", 0.25 * H_S) == pytest.approx(-9.4921875, abs=1e-9)


@pytest.mark.parametrize("joint", JOINTS)
def test_time_wraps_with_the_period(joint):
    t_s = np.linspace(0.0, PERIOD_S, 37, endpoint=False)
    base = angle_deg(THESIS_GAIT, joint, t_s)
    assert angle_deg(THESIS_GAIT, joint, t_s + PERIOD_S) == pytest.approx(base, abs=1e-9)
    assert angle_deg(THESIS_GAIT, joint, t_s + 5 * PERIOD_S) == pytest.approx(base, abs=1e-9)
    # Negative time: -0.1 s is 0.7 s into the cycle.
    assert angle_deg(THESIS_GAIT, joint, -0.1) == pytest.approx(
        angle_deg(THESIS_GAIT, joint, 0.7), abs=1e-9
    )
    assert angle_deg(THESIS_GAIT, joint, t_s - PERIOD_S) == pytest.approx(base, abs=1e-9)


@pytest.mark.parametrize("joint", JOINTS)
def test_value_and_slope_are_continuous_at_inner_waypoints(joint):
    eps_s = 1e-6
    waypoints = THESIS_GAIT.waypoints_deg[joint]
    slopes = slopes_deg_per_s(THESIS_GAIT, joint)
    for k in range(1, len(waypoints) - 1):
        t_k = THESIS_GAIT.times_s[k]
        before = angle_deg(THESIS_GAIT, joint, t_k - eps_s)
        at = angle_deg(THESIS_GAIT, joint, t_k)
        after = angle_deg(THESIS_GAIT, joint, t_k + eps_s)
        assert before == pytest.approx(waypoints[k], abs=1e-3)
        assert after == pytest.approx(waypoints[k], abs=1e-3)
        # One-sided differences on each side both approach the shared Hermite slope.
        assert (at - before) / eps_s == pytest.approx(slopes[k], abs=1e-2)
        assert (after - at) / eps_s == pytest.approx(slopes[k], abs=1e-2)


def test_angles_deg_is_vectorised_over_time_for_every_joint():
    t_s = np.linspace(-1.0, 2.0, 11)
    result = angles_deg(THESIS_GAIT, t_s)
    assert set(result) == set(JOINTS)
    for joint in JOINTS:
        assert result[joint].shape == t_s.shape
        assert result[joint] == pytest.approx(angle_deg(THESIS_GAIT, joint, t_s))
    scalar = angles_deg(THESIS_GAIT, 0.0)
    assert scalar == {"hip": -10.0, "knee": 10.0, "ankle": -7.5}


def test_unknown_joint_is_a_config_error():
    with pytest.raises(ConfigError, match="elbow"):
        angle_deg(THESIS_GAIT, "elbow", 0.0)


def test_plot_writes_a_png(tmp_path):
    out = tmp_path / "plots" / "gait.png"
    assert plot_gait(THESIS_GAIT, out) == out
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The temporary file was renamed over the target, not left behind.
    assert sorted(p.name for p in out.parent.iterdir()) == ["gait.png"]
