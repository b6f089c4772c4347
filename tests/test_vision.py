"""Detection accuracy against the renderer's ground truth, and detection's error handling.

30 rendered ball scenes (0.5-2.5 m, bearings across the view, in-plane rotations 0-180 deg)
and 10 ball-free views are rendered once per module and searched with every detector this
OpenCV build has. Truth: the ball's segmentation mask (pixels) and its placed position (world).
"""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.experiments import detection_accuracy as vision_accuracy
from biped_cli.experiments.detection import load_reference
from biped_cli.sim import scene
from biped_cli.vision import features as vision
from biped_cli.vision import localization

CFG = VisionConfig()
DETECTORS = vision.available_detectors()


@pytest.fixture(scope="module")
def shots():
    """Rendered frames: (ball scenes, ball-free scenes) from the URDF's torso camera."""
    with scene.SceneRenderer(CFG, scene.robot_camera(CFG)) as r:
        balls = [r.render(xy, rot) for xy, rot in vision_accuracy.ball_grid()]
        empty = [r.render(None, **v) for v in vision_accuracy.no_ball_views(CFG)]
    return balls, empty


@pytest.fixture(scope="module", params=DETECTORS)
def results(request, shots):
    """Per detector: (cfg, scores of the ball scenes, detections of the ball-free scenes)."""
    cfg = replace(CFG, detector=request.param)
    ref = vision.prepare_reference(load_reference(cfg), cfg)
    balls, empty = shots
    scores = [vision_accuracy.score(vision.detect(ref, s.bgr, cfg), s, cfg) for s in balls]
    nothing = [vision.detect(ref, s.bgr, cfg) for s in empty]
    return cfg, scores, nothing


def test_grid_covers_the_brief(shots):
    balls, empty = shots
    dist = [localization.distance_from_robot(s.ball_xy) for s in balls]
    assert len(balls) >= 30 and len(empty) >= 10
    assert min(dist) <= 0.5 + 1e-9 and max(dist) >= 2.5 - 1e-9
    assert min(s.rotation_deg for s in balls) == 0 and max(s.rotation_deg for s in balls) >= 170
    assert all(s.ball_mask.sum() > 200 for s in balls)  # every ball is really in the frame
    assert not any(s.ball_mask.any() for s in empty)


def test_found_in_at_least_90_percent(results):
    cfg, scores, _ = results
    good = [s for s in scores if s.found and s.centre_error_radii < 0.15
            and s.world_error_m < 0.05]
    assert len(good) >= 0.9 * len(scores), f"{cfg.detector}: {len(good)}/{len(scores)}"


def test_centre_within_015_radii_where_found(results):
    cfg, scores, _ = results
    errors = [s.centre_error_radii for s in scores if s.found]
    assert errors and max(errors) < 0.15, cfg.detector


def test_world_position_within_5cm_where_found(results):
    cfg, scores, _ = results
    depth = [s.world_error_m for s in scores if s.found]
    plane = [s.plane_error_m for s in scores if s.found]
    assert max(depth) < 0.05 and max(plane) < 0.05, cfg.detector


def test_no_ball_gives_none_every_time(results):
    cfg, _, nothing = results
    assert all(d is None for d in nothing), cfg.detector


def test_detection_is_deterministic(shots):
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    frame = shots[0][17].bgr
    a, b = vision.detect(ref, frame, CFG), vision.detect(ref, frame, CFG)
    assert a is not None and a.affine == b.affine and a.n_inliers == b.n_inliers


def test_detection_fields_are_consistent(shots):
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    det = vision.detect(ref, shots[0][12].bgr, CFG)
    assert det is not None and det.detector == CFG.detector
    assert det.n_inliers <= det.n_matches == len(det.matches) == len(det.inliers)
    assert det.n_inliers >= CFG.min_inliers and det.ncc >= CFG.min_ncc
    poly = np.asarray(det.polygon_px)
    assert poly.shape == (4, 2)
    assert np.allclose(poly.mean(axis=0), det.centre_px, atol=1.0)  # centre of the outline
    assert det.bottom_left_px in [tuple(p) for p in det.polygon_px]
    assert det.matches[:, 0].max() < len(det.reference_keypoints)
    assert det.matches[:, 1].max() < len(det.scene_keypoints)


# --- bad input ------------------------------------------------------------------------------

def test_missing_or_empty_images_raise_config_error():
    ref = load_reference(CFG)
    with pytest.raises(ConfigError, match="scene image is missing"):
        vision.detect(ref, None, CFG)
    with pytest.raises(ConfigError, match="reference image is missing"):
        vision.detect(np.zeros((0, 0, 3), np.uint8), np.zeros((480, 640, 3), np.uint8), CFG)
    with pytest.raises(ConfigError, match="shape"):
        vision.detect(ref, np.zeros((4, 4, 3), np.uint8), CFG)


def test_textureless_images_raise_config_error():
    ref = load_reference(CFG)
    flat = np.full((480, 640, 3), 128, np.uint8)
    with pytest.raises(ConfigError, match="no usable texture"):
        vision.detect(ref, flat, CFG)
    with pytest.raises(ConfigError, match="no usable texture"):
        vision.prepare_reference(np.full((200, 200, 3), 90, np.uint8), CFG)


def test_unknown_and_unavailable_detectors_raise_config_error():
    with pytest.raises(ConfigError, match="unknown detector"):
        vision.make_detector("akaze", 100)
    if "surf" not in DETECTORS:
        with pytest.raises(ConfigError, match="non-free"):
            vision.make_detector("surf", 100)


def test_reference_described_with_another_detector_is_rejected():
    ref = vision.prepare_reference(load_reference(CFG), replace(CFG, detector="sift"))
    with pytest.raises(ConfigError, match="described with sift"):
        vision.detect(ref, np.random.default_rng(0).integers(0, 255, (480, 640, 3), np.uint8),
                      replace(CFG, detector="orb"))


def test_message_lines_are_single_lines():
    for bad in (None, np.full((480, 640, 3), 7, np.uint8)):
        with pytest.raises(ConfigError) as info:
            vision.detect(load_reference(CFG), bad, CFG)
        assert "\n" not in str(info.value)


def test_grayscale_scene_is_accepted(shots):
    gray = cv2.cvtColor(shots[0][7].bgr, cv2.COLOR_BGR2GRAY)
    assert vision.detect(load_reference(CFG), gray, CFG) is not None


def test_ball_in_any_orientation_is_mostly_found():
    """Beyond in-plane rotation: the ball shows random sides (not the reference's). Measured
    about 90 % with ORB (docs/vision.md); the band is wide so it checks the mechanism (outline
    refinement), not one seed's number."""
    if CFG.detector != "orb":
        pytest.skip("band measured for the ORB default")
    rng = np.random.default_rng(11)
    ref = vision.prepare_reference(load_reference(CFG), CFG)
    good = 0
    cases = vision_accuracy.random_balls(CFG, 20, seed=11)
    with scene.SceneRenderer(CFG, scene.default_camera(CFG)) as r:
        for xy, _ in cases:
            q = rng.normal(size=4)
            shot = r.render(xy, 0.0, orientation_xyzw=(q / np.linalg.norm(q)).tolist())
            s = vision_accuracy.score(vision.detect(ref, shot.bgr, CFG), shot, CFG)
            good += s.found and s.centre_error_radii < 0.15 and s.world_error_m < 0.05
    assert good >= 0.7 * len(cases)
