"""Detection on real photographs: the ball composited into scikit-image's sample photos.

The set (``tests/photo_scenes.py``) puts the shipped reference ball at radius 25-90 px, any
in-plane rotation, sometimes cut by the frame edge, into random crops of real photos, with a
lighting gradient, a colour cast, noise, blur and JPEG. The benchmark
(``benchmarks/bench_vision.py --photos``) reports the full set, both parts; here a smaller draw
of both parts, with another seed, checks the same bars.
"""

from __future__ import annotations

import cv2
import numpy as np
import photo_scenes
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.experiments.detection import load_reference
from biped_cli.vision import features as vision

CFG = VisionConfig()


@pytest.fixture(scope="module")
def ball():
    return load_reference(CFG)


@pytest.fixture(scope="module")
def ref(ball):
    return vision.prepare_reference(ball, CFG)


@pytest.fixture(scope="module")
def photo_set(ball):
    names = photo_scenes.TUNE + photo_scenes.HELD_OUT
    return photo_scenes.photo_set(names, ball, n_ball=36, n_empty=24, seed=2024)


def test_every_photo_has_a_stated_source():
    readme = (photo_scenes.PHOTO_DIR / "README.md").read_text()
    for name in photo_scenes.TUNE + photo_scenes.HELD_OUT:
        assert f"`{name}.jpg`" in readme
    assert not set(photo_scenes.TUNE) & set(photo_scenes.HELD_OUT)


def test_set_is_drawn_from_one_seed(ball):
    a = photo_scenes.make_scene("coffee", ball, np.random.default_rng(3))
    b = photo_scenes.make_scene("coffee", ball, np.random.default_rng(3))
    assert np.array_equal(a.bgr, b.bgr) and a.centre_px == b.centre_px
    assert a.bgr.shape == (480, 640, 3) and 25 <= a.radius_px <= 90


def test_balls_in_photos_are_found_within_015_radii(ref, photo_set):
    balls, _ = photo_set
    errors = [photo_scenes.centre_error_radii(vision.detect(ref, s.bgr, CFG), s) for s in balls]
    good = [e for e in errors if e is not None and e < 0.15]
    assert len(good) >= 0.9 * len(balls), f"{len(good)}/{len(balls)}: {errors}"


def test_ball_free_photos_give_no_ball(ref, photo_set):
    _, empty = photo_set
    found = [s.name for s in empty if vision.detect(ref, s.bgr, CFG) is not None]
    assert not found


def test_a_large_photo_is_searched_at_work_size_and_answered_in_its_own_pixels(ref, ball):
    scene = photo_scenes.make_scene("astronaut", ball, np.random.default_rng(8))
    big = cv2.resize(scene.bgr, (3000, 2250), interpolation=cv2.INTER_CUBIC)
    det = vision.detect(ref, big, CFG)
    assert det is not None and det.work_scale == pytest.approx(640 / 3000)
    f = 3000 / 640
    err = np.hypot(det.centre_px[0] / f - scene.centre_px[0],
                   det.centre_px[1] / f - scene.centre_px[1]) / scene.radius_px
    assert err < 0.15 and det.radius_px / f == pytest.approx(scene.radius_px, rel=0.15)
