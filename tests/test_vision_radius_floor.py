"""The radius floors of the centre refinement (vision.outline_min_radius, placer_min_radius):
a circle smaller than the transform's radius by more than the floor is not searched, so the
lit panels of a shaded ball cannot pull a shrunk circle off its centre."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_vision_placer import _disc_frame

from biped_cli.assets import asset_path
from biped_cli.config.vision import VisionConfig
from biped_cli.vision import placer
from biped_cli.vision.ballmask import refine_on_colour

FITTED = (np.array([160.0, 120.0]), 40.0)  # the transform's fit: right centre, radius 40
PLACED = (np.array([166.0, 120.0]), 40.0)  # the outline's answer, 0.15 R off


@pytest.fixture(scope="module")
def small_disc():
    return _disc_frame(radius=32.0)  # a disc 20 % smaller than the fitted radius


@pytest.mark.parametrize("name", list(placer.PLACER_FILES))
def test_the_placer_searches_no_circle_below_its_floor(small_disc, name):
    model = placer.load_placer(str(asset_path(placer.PLACER_FILES[name])))
    loose = placer.replace_centre(model, small_disc, 1.0, FITTED, PLACED, None, 0.8, -1e9,
                                  quality=(0.7, 0), radius_range=(0.8, 1.15))
    floored = placer.replace_centre(model, small_disc, 1.0, FITTED, PLACED, None, 0.8, -1e9,
                                    quality=(0.7, 0), radius_range=(0.97, 1.15))
    assert loose[1] < 0.9 * 40.0  # without the floor the disc's own radius wins
    assert floored[1] >= 0.97 * 0.96 * 40.0  # the fine step is 4 % about the coarse best


def test_the_colour_outline_starts_no_smaller_than_its_floor(small_disc):
    loose = refine_on_colour(small_disc, 1.0, PLACED[0], 40.0, 0.8, (0.8, 1.15))
    floored = refine_on_colour(small_disc, 1.0, PLACED[0], 40.0, 0.8, (0.97, 1.15))
    assert loose[1] < 0.85 * 40.0
    # the edge search's two fine steps are 5 % and 2 % about the coarse best
    assert floored[1] >= 0.97 * 0.95 * 0.98 * 40.0 - 1e-6


def test_the_floors_are_checked():
    cfg = VisionConfig()
    assert not cfg.validate()
    for name in ("outline_min_radius", "placer_min_radius"):
        for bad in (0.2, 1.3):
            assert f"vision.{name}" in " ".join(replace(cfg, **{name: bad}).validate())
