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


def test_detect_passes_the_floors_to_the_outline_and_the_placer(monkeypatch, small_disc):
    """features._place hands outline_min_radius (over the fit's anisotropy) to the colour
    outline and placer_min_radius to the placer."""
    from biped_cli.vision import features

    seen = {}

    def record(name, at):
        return lambda *a, **k: seen.update({name: a[at]})  # and place nothing (None)

    monkeypatch.setattr(features, "refine_on_colour", record("outline", 5))
    monkeypatch.setattr(features, "replace_centre", record("placer", 10))
    found = {"pairs": np.zeros((3, 2), int), "inliers": np.ones(3, bool), "ncc": 0.7,
             "pts": np.tile([160.0, 120.0, 1.0, 0.0, 0.0], (3, 1))}
    cfg = replace(VisionConfig(), outline_min_radius=0.9, placer_min_radius=0.8)
    sv = np.array([1.1, 1.1 / 1.21])  # anisotropy sqrt(1.21) = 1.1
    gray = small_disc[..., 1].copy()
    features._place(found, FITTED[0], FITTED[1], sv, gray, small_disc, 1.0, cfg)
    assert np.allclose(seen["outline"], (0.9 / 1.1, 1.15 * 1.1))
    assert np.allclose(seen["placer"], (0.8, 1.15))
