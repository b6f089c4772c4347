"""The colour outline as the ellipse a sphere makes off the optical axis
(``vision.outline_ellipse``): a ball at the frame's corner is elongated away from the axis,
and a circle fitted to one cut by the frame grows out of the frame, off its centre."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from biped_cli.vision.ballmask import refine_on_colour
from biped_cli.vision.silhouette import off_axis

FOCAL = 0.5 * 480 / np.tan(np.radians(30.0))  # 60 deg vertical field of view, 640x480


def _ellipse_frame(centre, across: float):
    """A white-and-black-checked sphere's outline at centre of a 640x480 frame on green:
    across-radius ``across``, elongated as ``off_axis`` says."""
    h, w = 480, 640
    e, d = off_axis(centre, (h, w), FOCAL)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    dx, dy = xx - centre[0], yy - centre[1]
    along, side = dx * d[0] + dy * d[1], -dx * d[1] + dy * d[0]
    inside = (along / (e * across)) ** 2 + (side / across) ** 2 < 1
    frame = np.zeros((h, w, 3), np.float32)
    frame[...] = (40, 120, 50)
    ball = np.where((np.floor(dx / across * 3) + np.floor(dy / across * 3)) % 2 == 0, 230, 30)
    frame[inside] = ball[inside][:, None]
    return cv2.GaussianBlur(frame, (0, 0), 0.8).clip(0, 255).astype(np.uint8), e


def test_off_axis_by_hand():
    assert off_axis((320.0, 240.0), (480, 640), 500.0) == (1.0, (1.0, 0.0))
    e, d = off_axis((320.0 + 300.0, 240.0 + 400.0), (480, 640), 500.0)
    assert e == pytest.approx(np.hypot(500.0, 500.0) / 500.0)
    assert d == pytest.approx((0.6, 0.8))


@pytest.mark.parametrize("centre", [(560.0, 440.0), (580.0, 450.0)])
def test_a_corner_ball_cut_by_the_frame_is_placed_on_its_ellipse(centre):
    frame, e = _ellipse_frame(centre, 40.0)
    d = off_axis(centre, (480, 640), FOCAL)[1]
    lowest = centre[1] + np.hypot(e * 40.0 * d[1], 40.0 * d[0])  # the ellipse's lowest row
    assert e > 1.2 and lowest > 480  # elongated, and cut at the bottom
    start = (centre[0] - 6.0, centre[1] - 6.0)
    err = {}
    for focal in (None, FOCAL):
        (u, v), r = refine_on_colour(frame, 1.0, start, 40.0 * np.sqrt(e), 0.8, (0.85, 1.15),
                                     focal_px=focal)
        err[focal] = np.hypot(u - centre[0], v - centre[1]) / 40.0
        if focal:
            assert r == pytest.approx(40.0, rel=0.05)  # the across-radius
    assert err[FOCAL] < 0.05 < 0.15 < err[None]


def test_on_the_axis_the_ellipse_is_the_circle():
    frame, e = _ellipse_frame((320.0, 240.0), 40.0)
    a = refine_on_colour(frame, 1.0, (314.0, 234.0), 40.0, 0.8, (0.85, 1.15))
    b = refine_on_colour(frame, 1.0, (314.0, 234.0), 40.0, 0.8, (0.85, 1.15), focal_px=FOCAL)
    assert e == 1.0 and np.allclose(a[0], b[0]) and a[1] == pytest.approx(b[1])
