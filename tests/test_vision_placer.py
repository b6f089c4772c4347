"""The learned placer (biped_cli/vision/placer.py): its features, its search, its training, and
that it only moves a centre when it clearly prefers its own circle."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from biped_cli.assets import asset_path
from biped_cli.config.vision import VisionConfig
from biped_cli.vision import placer


def _disc_frame(centre=(160.0, 120.0), radius=40.0, shade=False):
    """A white-and-black-spotted disc on green ground; with shade, its right side dark."""
    h, w = 240, 320
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    dx, dy = (xx - centre[0]) / radius, (yy - centre[1]) / radius
    inside = dx * dx + dy * dy < 1
    frame = np.zeros((h, w, 3), np.float32)
    frame[...] = (40, 120, 50)
    ball = np.where(((np.floor(dx * 3) + np.floor(dy * 3)) % 2 == 0), 230, 30)
    if shade:
        ball = ball * np.clip(1.0 - 0.6 * dx, 0.25, 1.0)
    frame[inside] = ball[inside][:, None]
    return cv2.GaussianBlur(frame, (0, 0), 0.8).clip(0, 255).astype(np.uint8)


@pytest.fixture(scope="module")
def shipped():
    p = placer.load_placer()
    assert p is not None, "biped_cli/data/ball_placer.npz is shipped"
    return p


def test_the_shipped_placer_fits_the_features(shipped):
    assert shipped.w1.shape[0] == placer.N_FEATURES == len(shipped.mean)
    frame = _disc_frame()
    m, to_map, _, _ = placer.circle_maps(frame, 1.0, (160.0, 120.0), 40.0, None)
    x = placer.features(m, to_map((160.0, 120.0))[None], [24.0])
    assert x.shape == (1, placer.N_FEATURES) and np.isfinite(shipped.score(x)).all()


@pytest.mark.parametrize("shade", [False, True])
def test_the_true_circle_scores_above_shifted_ones(shipped, shade):
    frame = _disc_frame(shade=shade)
    m, to_map, _, k = placer.circle_maps(frame, 1.0, (160.0, 120.0), 40.0, None)
    c, r = to_map((160.0, 120.0)), 40.0 * k
    shifted = [c + r * np.array([np.cos(a), np.sin(a)]) * 0.35 for a in np.linspace(0, 6, 6)]
    s = shipped.score(placer.features(m, np.array([c] + shifted), [r] * 7))
    assert s[0] > s[1:].max()


def test_the_search_finds_the_centre_from_a_third_of_a_radius_off(shipped):
    frame = _disc_frame()
    start = np.array([173.0, 112.0])  # 0.38 R off
    m, to_map, from_map, k = placer.circle_maps(frame, 1.0, start, 40.0, None)
    best = placer.search(shipped, m, to_map(start), 40.0 * k)
    assert np.hypot(*(from_map(best[0]) - (160.0, 120.0))) < 0.1 * 40.0


def test_the_search_keeps_the_matched_points_inside(shipped):
    frame = _disc_frame()
    m, to_map, _, k = placer.circle_maps(frame, 1.0, (160.0, 120.0), 40.0, None)
    far = to_map(np.array([[160.0 + 40.0 * 3, 120.0]]))  # a point no circle of ~R can hold
    assert placer.search(shipped, m, to_map((160.0, 120.0)), 40.0 * k, inside=far) is None


def test_the_margin_decides_whether_the_centre_moves(shipped):
    frame = _disc_frame()
    off = (np.array([172.0, 120.0]), 40.0)  # the outline's answer, 0.3 R off
    fitted = (np.array([168.0, 124.0]), 40.0)
    moved = placer.replace_centre(shipped, frame, 1.0, fitted, off, None, 0.8, -1e9)
    assert moved is not None and np.hypot(*(moved[0] - (160.0, 120.0))) < 4.0
    assert placer.replace_centre(shipped, frame, 1.0, fitted, off, None, 0.8, 1e9) is None


def test_training_is_seeded_and_learns_a_separable_rule(tmp_path):
    rng = np.random.default_rng(0)
    x = rng.normal(size=(3000, placer.N_FEATURES))
    y = (x[:, 3] - 0.5 * x[:, 7] > 0).astype(float)
    a, b = (placer.train(x, y, hidden=8, epochs=20, seed=4) for _ in range(2))
    assert np.array_equal(a.w1, b.w1)
    assert ((a.score(x) > 0) == (y > 0.5)).mean() > 0.95
    a.save(tmp_path / "p.npz")
    back = placer.load_placer(str(tmp_path / "p.npz"))
    assert np.allclose(back.score(x[:5]), a.score(x[:5]))
    assert placer.load_placer(str(tmp_path / "missing.npz")) is None



@pytest.fixture(scope="module")
def fit_model():
    p = placer.load_placer(str(asset_path(placer.PLACER_FILES["fit"])))
    assert p is not None, "biped_cli/data/ball_placer_fit.npz is shipped"
    return p


@pytest.mark.parametrize("name", list(placer.PLACER_FILES))
def test_each_placer_model_has_its_file_and_reads_its_features(name):
    p = placer.load_placer(str(asset_path(placer.PLACER_FILES[name])))
    assert p.fit_aware == (name == "fit")
    assert p.w1.shape[0] == placer.N_FEATURES + placer.N_FIT * p.fit_aware
    assert set(placer.PLACER_FILES) == set(VisionConfig.__dataclass_fields__["placer_model"]
                                           .metadata["choices"])


def test_fit_features_by_hand():
    fit = (np.array([10.0, 20.0]), 8.0, 0.7, 2)
    x = placer.fit_features([[10.0, 20.0], [14.0, 23.0]], [8.0, 4.0], fit)
    assert np.allclose(x, [[0.0, 0.0, 0.7, 1.0], [5.0 / 8.0, np.log(0.5), 0.7, 1.0]])


def test_the_fit_model_prefers_the_true_circle_to_one_shrunk_onto_the_lit_side(fit_model):
    # the shaded disc's right side is dark: a circle 15 % small, shifted 0.15 R to the lit
    # left, lies on the lit panels' edge; the fit model calls it not the ball (the first
    # model, whose labels ignored the radius, scores it above 0)
    frame = _disc_frame(shade=True)
    m, to_map, _, k = placer.circle_maps(frame, 1.0, (160.0, 120.0), 40.0, None)
    c, r = to_map((160.0, 120.0)), 40.0 * k
    fit = (c + (0.25 * r, 0.0), r * 0.97, 0.7, 1)
    shrunk = c - (0.15 * r, 0.0)
    s = fit_model.score(placer.describe(fit_model, m, np.array([c, shrunk]), [r, 0.85 * r], fit))
    assert s[1] < 0.0 < s[0]


def test_the_fit_model_moves_the_centre_only_past_its_margin(fit_model):
    frame = _disc_frame()
    off = (np.array([172.0, 120.0]), 40.0)  # the outline's answer, 0.3 R off
    fitted = (np.array([168.0, 124.0]), 40.0)
    moved = placer.replace_centre(fit_model, frame, 1.0, fitted, off, None, 0.8, -1e9,
                                  quality=(0.7, 1))
    assert moved is not None and np.hypot(*(moved[0] - (160.0, 120.0))) < 4.0
    assert placer.replace_centre(fit_model, frame, 1.0, fitted, off, None, 0.8, 1e9,
                                 quality=(0.7, 1)) is None
