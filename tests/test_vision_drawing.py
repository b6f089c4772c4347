"""The detection figures (thesis Figs 9.8-9.11) are drawn from a Detection into PNG files."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.experiments.detection import load_reference
from biped_cli.outputs.pngs import PngWriter
from biped_cli.sim import scene
from biped_cli.vision import drawing
from biped_cli.vision import features as vision

CFG = VisionConfig()


@pytest.fixture(scope="module")
def detected():
    with scene.SceneRenderer(CFG, scene.default_camera(CFG)) as r:
        shot = r.render((1.4, 0.2), 120.0)
    reference = load_reference(CFG)
    ref = vision.prepare_reference(reference, CFG)
    det = vision.detect(ref, shot.bgr, CFG)
    assert det is not None
    return reference, ref, shot.bgr, det


def test_draw_all_writes_the_four_figures(detected, tmp_path):
    reference, ref, frame, det = detected
    files = drawing.draw_all(reference, frame, det, ref.keypoints, det.scene_keypoints,
                             tmp_path)
    assert set(files) == {"reference_points", "scene_points", "matches", "detected"}
    for path in files.values():
        assert cv2.imread(str(path)) is not None
    matches = cv2.imread(str(files["matches"]))
    # Two montages (reference | scene) stacked, each under a title band.
    assert matches.shape[1] == reference.shape[1] + frame.shape[1]
    assert matches.shape[0] == 2 * (frame.shape[0] + 26)


def test_without_a_detection_only_the_point_figures_are_drawn(detected, tmp_path):
    reference, ref, frame, _ = detected
    files = drawing.draw_all(reference, frame, None, ref.keypoints, np.zeros((0, 5)), tmp_path)
    assert set(files) == {"reference_points", "scene_points"}
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in files.values())


def test_detected_outline_is_drawn_where_the_ball_is(detected, tmp_path):
    _, _, frame, det = detected
    img = cv2.imread(str(drawing.draw_detected(frame, det, tmp_path / "d.png")))
    colour = img[26:, frame.shape[1] + 6:]  # the colour panel, below its title band
    x, y = (int(round(v)) for v in det.polygon_px[0])
    patch = colour[max(y - 2, 0):y + 3, max(x - 2, 0):x + 3].reshape(-1, 3)
    assert any((p == drawing.YELLOW).all() for p in patch)


def test_points_title_states_the_count_drawn():
    assert drawing.points_title(472, "reference points") == "472 reference points"


def test_strongest_points_keeps_at_most_n(detected):
    _, _, frame, _ = detected
    pts = vision.strongest_points(frame, CFG)
    assert 0 < len(pts) <= CFG.frame_points
    assert (np.diff(pts[:, 3]) <= 0).all()  # strongest first


def test_png_writer_writes_the_same_pixels_when_its_block_ends(tmp_path):
    rng = np.random.default_rng(3)
    images = {tmp_path / f"{k}.png": rng.integers(0, 256, (40 + k, 60, 3), dtype=np.uint8)
              for k in range(5)}
    with PngWriter(workers=2) as png:
        for path, image in images.items():
            png.add(path, image)
        assert not list(tmp_path.iterdir())  # encoded on the workers, not yet written
    for path, image in images.items():
        assert np.array_equal(cv2.imread(str(path)), image)


def test_png_writer_writes_nothing_after_an_error(tmp_path):
    image = np.zeros((20, 20, 3), np.uint8)
    with pytest.raises(KeyboardInterrupt), PngWriter() as png:
        png.add(tmp_path / "a.png", image)
        raise KeyboardInterrupt
    assert not list(tmp_path.iterdir())
