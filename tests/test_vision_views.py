"""The parts issue 19 added for the 3-D shaded ball: synthesised reference views, the colour
model of the ball against its ground, contrast peaks for small balls, and large JPEGs decoded
reduced. (Their effect on the broader set is measured by benchmarks/bench_vision_balls.py;
docs/vision.md has the ablation.)"""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import numpy as np
import photo_scenes
import pytest
import textures

from biped_cli.config.vision import VisionConfig
from biped_cli.experiments import detection as detection_run
from biped_cli.experiments.detection import load_reference
from biped_cli.vision import ballmask, candidates
from biped_cli.vision import features as vision
from biped_cli.vision.reference import tilted_view

CFG = VisionConfig()


@pytest.fixture(scope="module")
def flat():
    return load_reference(CFG)


def _gray_mask(flat):
    return cv2.cvtColor(flat[..., :3], cv2.COLOR_BGR2GRAY), flat[..., 3]


def test_a_view_at_no_tilt_is_the_reference(flat):
    gray, mask = _gray_mask(flat)
    g, m = tilted_view(gray, mask, 0.0, 0.0)
    inside = m > 0
    assert inside.sum() > 0.6 * (mask > 0).sum()  # the grazing rim is left out
    assert np.abs(g[inside].astype(int) - gray[inside]).max() <= 1


def test_a_tilted_view_sees_the_sphere_from_the_side():
    """A dot on the reference's sphere at 35 deg towards the image's +x comes to the centre
    of the view tilted 35 deg that way; the reference's centre moves to -x."""
    n = 201
    gray = np.full((n, n), 200, np.uint8)
    mask = np.zeros((n, n), np.uint8)
    cv2.circle(mask, (100, 100), 100, 255, -1)
    r, c = n / 2.0, (n - 1) / 2.0
    dot = (int(round(c + r * math.sin(math.radians(35)))), 100)
    cv2.circle(gray, dot, 4, 0, -1)
    g, m = tilted_view(gray, mask, 35.0, 0.0)
    ys, xs = np.nonzero((g < 100) & (m > 0))
    assert abs(xs.mean() - c) < 2 and abs(ys.mean() - c) < 2
    assert m[100, 5] > 0 and m[100, n - 5] == 0  # the side the reference did not see is out


def test_the_reference_holds_its_views(flat):
    ref = vision.prepare_reference(flat, CFG)
    assert len(ref.views) == 1 + len(CFG.view_directions_deg)
    assert ref.view_of.shape == (len(ref.keypoints),)
    assert set(np.unique(ref.view_of)) == set(range(len(ref.views)))
    alone = vision.prepare_reference(flat, replace(CFG, view_directions_deg=()))
    assert len(alone.views) == 1 and len(alone.keypoints) == (ref.view_of == 0).sum()


def _ball_on(kind: str, radius: float, centre, seed: int = 3):
    rng = np.random.default_rng(seed)
    frame = textures.texture(kind, rng)
    frame = photo_scenes._paste_ball(frame, load_reference(CFG), centre, radius, 20.0)
    return np.clip(frame, 0, 255).astype(np.uint8)


def test_the_colour_model_tells_the_ball_from_grass():
    centre, radius = (300.0, 220.0), 60.0
    frame = _ball_on("grass", radius, centre)
    prob, s, (x0, y0) = ballmask.ball_probability(frame, (330.0, 220.0), radius)  # 0.5 R off
    h, w = prob.shape
    yy, xx = np.mgrid[0:h, 0:w]
    d = np.hypot(xx / s + x0 - centre[0], yy / s + y0 - centre[1]) / radius
    assert prob[d < 0.9].mean() > 170 and prob[(d > 1.2) & (d < 2.0)].mean() < 60


def test_the_colour_outline_recovers_an_off_centre_estimate():
    centre, radius = (300.0, 220.0), 60.0
    frame = _ball_on("gravel", radius, centre)
    got = ballmask.refine_on_colour(frame, 1.0, (325.0, 205.0), 55.0, 0.8, (0.85, 1.2))
    assert got is not None
    (u, v), r = got
    assert math.hypot(u - centre[0], v - centre[1]) < 0.1 * radius
    assert abs(r / radius - 1) < 0.1


def test_a_small_ball_on_gravel_is_a_contrast_peak():
    centre, radius = (420.0, 130.0), 18.0
    gray = cv2.cvtColor(_ball_on("gravel", radius, centre), cv2.COLOR_BGR2GRAY)
    boxes = candidates.contrast_peaks(gray, CFG)
    assert 0 < len(boxes) <= CFG.contrast_peaks
    x, y, w, h = boxes[0]
    assert x <= centre[0] <= x + w and y <= centre[1] <= y + h
    assert not candidates.contrast_peaks(gray, replace(CFG, contrast_peaks=0))


def test_a_large_jpeg_is_decoded_reduced_and_placed_in_full_pixels(tmp_path):
    centre, radius = (300.0, 220.0), 50.0
    small = _ball_on("grass", radius, centre)
    big = cv2.resize(small, None, fx=5, fy=5, interpolation=cv2.INTER_CUBIC)  # 3200x2400
    path = tmp_path / "big.jpg"
    cv2.imwrite(str(path), big, [cv2.IMWRITE_JPEG_QUALITY, 90])
    image, size = detection_run.read_scene(path, 1280)
    assert size == (3200, 2400) and image.shape[:2] == (1200, 1600)  # decoded at 1/2
    s = detection_run.run_detection(CFG, None, 0.0, tmp_path / "out", scene_path=path)
    assert s["image_size_px"] == [3200, 2400]
    u, v = s["detection"]["centre_px"]
    assert math.hypot(u - 5 * centre[0], v - 5 * centre[1]) < 0.1 * 5 * radius
    assert s["detection"]["radius_px"] == pytest.approx(5 * radius, rel=0.1)
    assert s["figure_scale"] == pytest.approx(1280 / 3200)


def test_a_png_or_a_small_jpeg_is_read_whole(tmp_path):
    img = _ball_on("grass", 30.0, (200.0, 200.0))
    for name in ("a.png", "a.jpg"):
        cv2.imwrite(str(tmp_path / name), img)
        image, size = detection_run.read_scene(tmp_path / name, 1280)
        assert image.shape[:2] == (480, 640) and size == (640, 480)


def test_the_disc_fit_finds_a_speckled_ball_half_a_radius_off():
    """A ball-probability map speckled like gravel's: the disc holding the most ball is the
    ball, found from an estimate half a radius off, and None when it cannot hold the matches."""
    rng = np.random.default_rng(4)
    yy, xx = np.mgrid[0:120, 0:120]
    ball = np.hypot(xx - 62.0, yy - 55.0) < 24.0
    prob = np.where(ball, 200.0, 60.0) + rng.normal(0, 60, ball.shape)
    prob = np.clip(prob, 0, 255).astype(np.float32)
    (u, v), r, score = ballmask.fit_disc(prob, (74.0, 55.0), 24.0, 0.8, (0.85, 1.2))
    assert math.hypot(u - 62.0, v - 55.0) < 0.1 * 24.0 and abs(r / 24.0 - 1) < 0.1
    assert score > 0.3
    far = np.array([[5.0, 5.0], [115.0, 115.0]])  # matched points no disc of this size holds
    assert ballmask.fit_disc(prob, (74.0, 55.0), 24.0, 0.8, (0.85, 1.2), far) is None


def test_a_region_is_described_again_smaller_only_when_the_first_width_fails(monkeypatch):
    from biped_cli.vision import matching

    widths = []
    monkeypatch.setattr(matching, "_search_region_at",
                        lambda ref, det, gray, box, cfg, target, own_only=False:
                        widths.append((target, cfg.min_ncc)))
    matching.search_region(None, None, None, (0, 0, 50, 50), CFG)
    assert widths == [(CFG.region_target_px, CFG.min_ncc),
                      *((t, CFG.region_retry_min_ncc) for t in CFG.region_retry_px)]
    widths.clear()
    matching.search_region(None, None, None, (0, 0, 50, 50), CFG, own_only=True)
    assert widths == [(CFG.region_target_px, CFG.min_ncc)]  # the quick look: one width


def test_the_quick_look_at_a_region_fits_the_reference_alone():
    """own_only: the reference's own points only, at one width (no views, no retry)."""
    from biped_cli.vision import matching

    centre, radius = (300.0, 220.0), 30.0
    gray = cv2.cvtColor(_ball_on("grass", radius, centre), cv2.COLOR_BGR2GRAY)
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    side = int(2.6 * radius) + 4
    box = (int(centre[0] - side / 2), int(centre[1] - side / 2), side, side)
    found = matching.search_region(ref, vision.make_detector(CFG.detector, CFG.n_scene_points),
                                   gray, box, CFG, own_only=True)
    assert found is not None and found["view"] == 0
    assert (ref.view_of[found["pairs"][:, 0]] == 0).all()
    a = found["affine"]
    fitted = a[:, :2] @ ref.centre + a[:, 2]
    assert math.hypot(*(fitted - centre)) < 0.15 * radius


def test_the_retry_settings_are_checked():
    bad = replace(CFG, region_retry_px=(5.0,), region_retry_min_ncc=2.0,
                  region_retry_min_inliers=2)
    problems = " ".join(bad.validate())
    for name in ("region_retry_px", "region_retry_min_ncc", "region_retry_min_inliers"):
        assert f"vision.{name}" in problems
    assert not replace(CFG, region_retry_px=()).validate()


def test_every_synthesised_view_is_fitted_up_to_views_fitted(monkeypatch):
    """The reference's own matches first, then the views most matched first: with
    views_fitted 1 only the most matched view, with 2 the other as well."""
    from types import SimpleNamespace

    from biped_cli.vision import matching

    ref = SimpleNamespace(view_of=np.repeat([0, 1, 2], [10, 12, 14]), views=((), (), ()))
    pairs = np.c_[np.arange(36), np.arange(36)]
    fitted = []
    monkeypatch.setattr(matching, "_verify_view",
                        lambda ref, pts, pairs, gray, cfg, size_range, view:
                        fitted.append(view))
    for n, want in ((1, [0, 2]), (2, [0, 2, 1]), (0, [0])):
        fitted.clear()
        assert matching.verify(ref, None, pairs, None, replace(CFG, views_fitted=n),
                               (1, 100)) is None
        assert fitted == want, n
    fitted.clear()
    matching.verify(ref, None, pairs, None, CFG, (1, 100), views=1)  # the reference alone
    assert fitted == [0]


def test_a_large_vote_peak_is_described_afresh_last_at_the_strict_bar(monkeypatch):
    """large_regions: a vote peak too large to upscale whose whole-frame points do not
    verify has its region described afresh, verified at the retry's bar, after every other
    search (the other scales included); off, it has not."""
    big = candidates.Candidate((320.0, 240.0), 90.0, 30, np.zeros((0, 2), int))
    calls = []
    monkeypatch.setattr(vision, "vote_candidates", lambda *a: [big])
    monkeypatch.setattr(vision, "verify", lambda *a, **k: calls.append("verify"))
    monkeypatch.setattr(vision, "contrast_blobs", lambda gray, cfg: [])
    monkeypatch.setattr(vision, "contrast_peaks", lambda gray, cfg: [])
    monkeypatch.setattr(vision, "search_region",
                        lambda ref, det, gray, box, cfg, **k: calls.append((box, k)))
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    gray = np.random.default_rng(0).integers(0, 255, (480, 640), np.uint8)
    assert vision._search(ref, gray, CFG) is None
    regions = [c for c in calls if c != "verify"]
    assert len(regions) == 1 and calls[-1] is regions[0], calls
    box, kw = regions[0]
    assert max(box[2:]) > 2.6 * CFG.region_max_radius_px and kw == {"strict": True}
    calls.clear()
    assert vision._search(ref, gray, replace(CFG, large_regions=False)) is None
    assert all(c == "verify" for c in calls)  # as before: it rests on the frame's points


def test_a_large_region_verifies_at_the_retry_bar(monkeypatch):
    from biped_cli.vision import matching

    bars = []
    monkeypatch.setattr(matching, "_search_region_at",
                        lambda ref, det, gray, box, cfg, target, own_only=False:
                        bars.append((target, cfg.min_ncc, cfg.min_inliers)))
    matching.search_region(None, None, None, (0, 0, 300, 300), CFG, strict=True)
    hard = (CFG.region_retry_min_ncc, CFG.region_retry_min_inliers)
    assert bars == [(CFG.region_target_px, *hard), *((t, *hard) for t in CFG.region_retry_px)]


def test_the_search_settings_are_checked():
    problems = " ".join(replace(CFG, views_fitted=-1).validate())
    assert "vision.views_fitted" in problems
    assert not replace(CFG, views_fitted=1, large_regions=False).validate()


def test_the_disc_fit_takes_a_centre_half_a_pixel_from_the_far_edge():
    """A candidate centre within half a pixel of the map's far edge rounds onto the edge
    (it used to index past it)."""
    prob = np.zeros((77, 90), np.float32)
    prob[50:77, 60:90] = 255.0
    got = ballmask.fit_disc(prob, (80.0, 76.7), 10.0, 0.8, (0.85, 1.2))
    assert got is not None and got[0][1] <= 76.7


def test_a_wide_contrast_peak_is_searched_and_a_wide_blob_is_not(monkeypatch):
    """The widest contrast peaks' boxes exceed a small region's; with large_regions they
    are searched, last (they were always skipped as too big); a blob that wide still is
    not."""
    wide_blob, wide_peak = (10, 10, 130, 130), (300, 200, 130, 130)
    calls = []
    monkeypatch.setattr(vision, "vote_candidates", lambda *a: [])
    monkeypatch.setattr(vision, "contrast_blobs", lambda gray, cfg: [wide_blob])
    monkeypatch.setattr(vision, "contrast_peaks", lambda gray, cfg: [wide_peak])
    monkeypatch.setattr(vision, "search_region",
                        lambda ref, det, gray, box, cfg, **k: calls.append(box))
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    gray = np.random.default_rng(0).integers(0, 255, (480, 640), np.uint8)
    large = []
    assert vision._search_scale(ref, gray, CFG, blobs=True, large=large) is None
    assert calls == [] and large == [wide_peak]  # kept for the last search
    assert vision._search(ref, gray, CFG) is None
    assert calls == [wide_peak]
    calls.clear()
    assert vision._search(ref, gray, replace(CFG, large_regions=False)) is None
    assert calls == []


def test_the_contrast_peak_margin_sets_the_box():
    centre, radius = (420.0, 130.0), 18.0
    gray = cv2.cvtColor(_ball_on("gravel", radius, centre), cv2.COLOR_BGR2GRAY)
    a = candidates.contrast_peaks(gray, CFG)[0]
    b = candidates.contrast_peaks(gray, replace(CFG, contrast_peak_margin=3.4))[0]
    assert b[2] == pytest.approx(2 * (a[2] - 4) + 4, abs=2)
    assert "vision.contrast_peak_margin" in " ".join(
        replace(CFG, contrast_peak_margin=0.5).validate())
