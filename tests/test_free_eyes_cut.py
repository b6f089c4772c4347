"""The free walker counts a look only when the ball lies inside the frame, up to the cut
``free.look_cut_max_radii`` allows (a ball cut by the frame's edge is placed less well)."""

from types import SimpleNamespace

import pytest

from biped_cli.config import resolve
from biped_cli.locomotion.freeeyes import _whole

FRAME = SimpleNamespace(image_width=320, image_height=240)


def test_zero_counts_only_a_ball_wholly_inside():
    assert resolve(None, {}).free.look_cut_max_radii == 0.15  # the default, with the fit placer
    assert _whole((160.0, 120.0), 25.0, FRAME)
    assert _whole((160.0, 215.0), 25.0, FRAME)  # touching the bottom edge
    assert not _whole((160.0, 215.8), 25.4, FRAME)  # 1.2 px past it


@pytest.mark.parametrize("centre, radius, counted", [
    ((160.0, 215.8), 25.4, True),  # 1.2 px past the bottom edge: 0.05 R
    ((160.0, 218.5), 25.0, True),  # 3.5 px: 0.14 R
    ((160.0, 219.0), 25.0, False),  # 4 px: 0.16 R
    ((10.0, 120.0), 25.0, False),  # 15 px past the left edge: 0.6 R
    ((311.0, 12.0), 10.0, True),  # 1 px past the right edge, 2 px inside the top: 0.1 R
])
def test_a_cut_of_up_to_the_setting_counts(centre, radius, counted):
    assert _whole(centre, radius, FRAME, 0.15) == counted
