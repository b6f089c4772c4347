"""run_detection's outputs, the scenario key, image reading and the vision settings."""

from __future__ import annotations

import json
from dataclasses import fields, replace

import cv2
import numpy as np
import pytest
from openpyxl import load_workbook

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError, NotFoundError
from biped_cli.experiments import detection as detection_run

CFG = VisionConfig()
DEFAULT_CAMERA = {"source": "default"}
FIGURES = ("fig9_8_reference_points.png", "fig9_9_scene_points.png", "fig9_10_matches.png",
           "fig9_11_detected.png")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("detect")
    return out, detection_run.run_detection(CFG, (1.8, -0.3), 75.0, out,
                                            camera_params=DEFAULT_CAMERA)


def test_run_writes_every_output(run):
    out, summary = run
    for name in (*FIGURES, "scene.png", "detection.json", "Detection.xlsx"):
        assert (out / name).is_file(), name
    for name in (*FIGURES, "scene.png"):
        assert cv2.imread(str(out / name)) is not None, name
    assert not list(out.glob(".*.tmp"))  # temporaries were renamed away
    assert json.loads((out / "detection.json").read_text()) == json.loads(json.dumps(summary))


def test_run_localizes_the_ball(run):
    _, s = run
    assert s["found"] and s["detector"] == CFG.detector
    x, y, _ = s["localization"]["world_xyz_m"]
    assert abs(x - 1.8) < 0.05 and abs(y + 0.3) < 0.05
    assert abs(s["localization"]["distance_m"] - np.hypot(1.8, 0.3)) < 0.05
    assert s["ground_truth"]["centre_error_radii"] < 0.15
    assert s["scenario"] == "ball_x1.75_y-0.25"


def test_workbook_has_the_thesis_columns(run):
    out, s = run
    ws = load_workbook(out / "Detection.xlsx").active
    rows = list(ws.iter_rows(values_only=True))
    assert rows[0] == detection_run.XLSX_HEADERS and len(rows) == 2
    row = dict(zip(rows[0], rows[1], strict=True))
    assert row["Inliers"] == s["detection"]["n_inliers"]
    assert row["Matches"] == s["detection"]["n_matches"]
    assert row["Distance (m)"] == pytest.approx(s["localization"]["distance_m"])
    assert len(row["Transform (2x3)"].split()) == 6


def test_run_on_a_photo_localizes_by_the_camera_model(run, tmp_path):
    out, first = run
    s = detection_run.run_detection(CFG, None, 0.0, tmp_path / "photo",
                                    scene_path=out / "scene.png", camera_params=DEFAULT_CAMERA)
    assert s["localization"]["method"] == "camera model" and "ground_truth" not in s
    assert s["localization"]["idealised_sensor"] is False
    assert s["localization"]["world_xyz_m"][:2] == pytest.approx(
        first["localization"]["world_xyz_m"][:2], abs=0.05)


def test_no_ball_writes_outputs_then_raises_not_found(tmp_path):
    out = tmp_path / "empty"
    cv2.imwrite(str(tmp_path / "grass.png"), cv2.imread(str(
        detection_run.REFERENCE_PATH.parent / "ground_texture.png")))
    with pytest.raises(NotFoundError, match="no ball found"):
        detection_run.run_detection(CFG, None, 0.0, out, scene_path=tmp_path / "grass.png",
                                    camera_params=DEFAULT_CAMERA)
    summary = json.loads((out / "detection.json").read_text())
    assert summary["found"] is False and summary["detection"] is None
    assert (out / "Detection.xlsx").is_file() and (out / "fig9_9_scene_points.png").is_file()


def test_missing_and_unreadable_images_raise_config_error(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        detection_run.run_detection(CFG, None, 0.0, tmp_path, scene_path=tmp_path / "no.png")
    junk = tmp_path / "junk.png"
    junk.write_text("not an image")
    with pytest.raises(ConfigError, match="cannot be read"):
        detection_run.run_detection(CFG, None, 0.0, tmp_path, reference_path=junk)


def test_ball_out_of_view_and_bad_settings_raise_config_error(tmp_path):
    with pytest.raises(ConfigError, match="outside the camera's view"):
        detection_run.run_detection(CFG, (-2.0, 0.0), 0.0, tmp_path / "run",
                                    camera_params=DEFAULT_CAMERA)
    assert not (tmp_path / "run").exists()  # bad input leaves no run folder behind
    with pytest.raises(ConfigError, match="vision.detector"):
        detection_run.run_detection(replace(CFG, detector="brief"), None, 0.0, tmp_path)
    with pytest.raises(ConfigError, match="unknown camera parameter"):
        detection_run.run_detection(CFG, None, 0.0, tmp_path, camera_params={"zoom": 2})


@pytest.mark.parametrize("xy, grid, key", [
    ((1.49, 0.01), 0.25, "ball_x1.50_y0.00"),
    ((-0.13, 2.374), 0.25, "ball_x-0.25_y2.25"),
    ((-0.04, -0.04), 0.25, "ball_x0.00_y0.00"),
    ((2.0, 0.3), 0.5, "ball_x2.00_y0.50"),
    ((1.234, -0.678), 0.01, "ball_x1.23_y-0.68"),
])
def test_scenario_key_rounds_to_the_grid(xy, grid, key):
    assert detection_run.scenario_key(xy, grid) == key


def test_scenario_key_rejects_a_bad_grid():
    with pytest.raises(ConfigError):
        detection_run.scenario_key((1.0, 0.0), 0.0)


def test_vision_config_fields_are_documented_and_loader_friendly():
    assert CFG.validate() == []
    for f in fields(VisionConfig):
        assert f.metadata.get("help") and f.metadata.get("source"), f.name
        value = getattr(CFG, f.name)
        assert isinstance(value, (float, int, bool, str, tuple)), f.name
        if isinstance(value, tuple):
            assert all(isinstance(v, float) for v in value), f.name
    assert (CFG.n_reference_points, CFG.n_scene_points, CFG.ball_radius_m) == (200, 400, 0.11)


@pytest.mark.parametrize("change, words", [
    ({"detector": "akaze"}, "vision.detector"),
    ({"match_mode": "nearest"}, "vision.match_mode"),
    ({"n_scene_points": 0}, "vision.n_scene_points"),
    ({"ratio_threshold": 1.5}, "vision.ratio_threshold"),
    ({"min_inliers": 2}, "vision.min_inliers"),
    ({"reference_scales": ()}, "vision.reference_scales"),
    ({"ball_default_xy": (1.0,)}, "vision.ball_default_xy"),
    ({"far_m": 0.01}, "vision.far_m"),
    ({"view_tilt_deg": 90.0}, "vision.view_tilt_deg"),
    ({"view_scales": ()}, "vision.view_scales"),
    ({"contrast_peaks": -1}, "vision.contrast_peaks"),
    ({"outline_cue": "edges"}, "vision.outline_cue"),
])
def test_validate_names_the_bad_field(change, words):
    problems = replace(CFG, **change).validate()
    assert problems and any(words in p for p in problems)
