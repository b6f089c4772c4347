"""The broader ball set (tests/ball_scenes.py): what it holds, that it is drawn from one seed,
and detection on a small held-out draw of it (benchmarks/bench_vision_balls.py reports the
full set; the bars here are the measured rates less a margin, so they check the mechanism)."""

from __future__ import annotations

import ball_scenes
import numpy as np
import photo_scenes
import pytest
import textures

from biped_cli.config.vision import VisionConfig
from biped_cli.experiments.detection import load_reference
from biped_cli.vision import features as vision

CFG = VisionConfig()


@pytest.fixture(scope="module")
def flat():
    return load_reference(CFG)


@pytest.fixture(scope="module")
def held_out(flat):
    return (ball_scenes.ball_set("held_out", 2, 7, flat),
            ball_scenes.empty_set("held_out", 4, 7))


def test_every_source_is_known_and_the_parts_do_not_share_a_photo():
    readme = (photo_scenes.PHOTO_DIR / "README.md").read_text()
    tune, held = set(), set()
    for parts in ball_scenes.SOURCES.values():
        for part, sources in parts.items():
            for src in sources:
                what, name = src.split(":")
                assert what in ("tex", "photo"), src
                if what == "photo":
                    assert f"`{name}.jpg`" in readme, name
                    (tune if part == "tune" else held).add(name)
                else:
                    assert name in textures.KINDS
    assert not tune & held


def test_the_set_covers_the_brief(held_out):
    balls, empty = held_out
    radii = [s.radius_px for s in balls]
    assert min(radii) >= 15 and max(radii) <= 150
    assert {ball_scenes.band_of(r) for r in radii} == set(range(len(ball_scenes.BANDS_PX)))
    assert {s.kind for s in balls} == set(ball_scenes.KINDS) == {s.kind for s in empty}
    assert {s.style for s in balls} == {"flat", "3d"}
    assert max(s.occluded for s in balls) <= 0.3
    assert all(s.bgr.shape == (480, 640, 3) and s.centre_px is None for s in empty)


def test_the_set_is_drawn_from_one_seed(flat):
    sprites = ball_scenes.sprite_bank(3, n=2, side_px=160)
    a, b = (ball_scenes.make_ball_scene("grass", "tex:grass", 3, sprites, flat,
                                        np.random.default_rng(5)) for _ in range(2))
    assert np.array_equal(a.bgr, b.bgr) and a.centre_px == b.centre_px
    assert 100 <= a.radius_px <= 150


def test_the_chord_cuts_off_the_asked_fraction():
    for f in (0.05, 0.3, 0.5):
        d = ball_scenes._segment_offset(f)
        seg = (np.arccos(d) - d * np.sqrt(1 - d * d)) / np.pi
        assert seg == pytest.approx(f, abs=1e-6)


def test_held_out_balls_are_mostly_found_within_015_radii(held_out):
    """Measured on the full held-out set: see docs/vision.md (bench_vision_balls.py)."""
    balls, _ = held_out
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    good = 0
    for s in balls:
        det = vision.detect(ref, s.bgr, CFG)
        good += det is not None and np.hypot(det.centre_px[0] - s.centre_px[0],
                                              det.centre_px[1] - s.centre_px[1]) < \
            0.15 * s.radius_px
    assert good >= 0.75 * len(balls), f"{good}/{len(balls)}"  # 30/32 on this draw


def test_no_ball_is_found_where_there_is_none(held_out):
    """Grass, gravel, carpet and photos, half with a look-alike (spots, a plain sphere, a
    checkered disc, a honeycomb); the clock photo is a round look-alike too."""
    _, empty = held_out
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    found = [s.name for s in empty if vision.detect(ref, s.bgr, CFG) is not None]
    assert not found
