"""The scenario: the detected ball position keys the lookup tables (thesis 9.3.1, 9.4.3)."""

import json

import cv2
import numpy as np

from biped_cli.config import resolve
from biped_cli.experiments.detection import scenario_key
from biped_cli.experiments.scenario import run_in_scenario
from biped_cli.experiments.single import RunRequest


def request(tmp_path, phase="execution"):
    return RunRequest(
        joint="hip",
        phase=phase,
        strides=5,
        results=tmp_path,
        store=tmp_path / "lookup.sqlite",
        workbooks=False,
    )


def test_same_ball_reuses_the_table_and_a_moved_ball_learns_anew(tmp_path):
    cfg = resolve(None, {"run": {"backend": "grid", "scenario": "auto"}})
    seen, first = run_in_scenario(cfg, request(tmp_path), ball_xy=(1.5, 0.0))
    assert seen.scenario == "ball_x1.50_y0.00"
    assert [o.folder.name.split("-")[1] for o in first] == ["learning", "execution"]
    again_seen, again = run_in_scenario(cfg, request(tmp_path), ball_xy=(1.5, 0.0))
    assert again_seen.scenario == seen.scenario
    assert [o.folder.name.split("-")[1] for o in again] == ["execution"]  # no relearning
    meta = json.loads((again[0].folder / "run.json").read_text())
    assert meta["scenario"] == seen.scenario
    assert meta["table"]["run_dir"] == str(first[0].folder)
    assert meta["provenance"]["detection"]["found"]
    moved_seen, moved = run_in_scenario(cfg, request(tmp_path), ball_xy=(1.0, 0.4))
    assert moved_seen.scenario != seen.scenario
    assert [o.folder.name.split("-")[1] for o in moved] == ["learning", "execution"]


def test_scenario_key_rounds_to_the_grid():
    assert scenario_key((1.49, 0.02), 0.25) == "ball_x1.50_y0.00"
    assert scenario_key((1.49, -0.02), 0.25) == "ball_x1.50_y0.00"
    assert scenario_key((1.2, 0.4), 0.25) == "ball_x1.25_y0.50"


def test_detect_command_finds_the_ball(cli, tmp_path):
    code, out, err = cli("detect", "--ball", "1.2", "0.1", "--results", tmp_path)
    assert code == 0, err
    # camera ranging (the default): millimetres off, not exact, so the number is parsed
    x = float(out.split("world position x=")[1].split()[0])
    assert abs(x - 1.2) < 0.05 and "(camera model)" in out and "inliers" in out
    (folder,) = tmp_path.glob("detect-ball-x1.20-y0.10-r0-orb-*")
    summary = json.loads((folder / "detection.json").read_text())
    assert summary["found"] and (folder / "Detection.xlsx").exists()
    assert abs(summary["localization"]["world_xyz_m"][0] - 1.2) < 0.05
    # one number, one meaning: the console's point counts are the figures' and the JSON's
    assert (f"{summary['reference_keypoints']} reference points (Fig 9.8), "
            f"{summary['scene_keypoints']} {summary['scene_keypoints_are']} (Fig 9.9)") in out
    assert summary["scene_keypoints"] == summary["detection"]["n_scene_keypoints"]


def test_detect_folder_names_the_detector_and_settings(cli, tmp_path):
    assert cli("detect", "--ball", "1.2", "0.1", "--results", tmp_path)[0] == 0
    assert cli("detect", "--ball", "1.2", "0.1", "--detector", "sift",
               "--results", tmp_path)[0] == 0
    cfg = tmp_path / "fine.yaml"
    cfg.write_text("vision:\n  ratio_threshold: 0.8\n")
    assert cli("detect", "--ball", "1.2", "0.1", "--config", cfg, "--results", tmp_path)[0] == 0
    names = sorted(p.name for p in tmp_path.glob("detect-*"))
    assert len(names) == 3 and sum("-sift-" in n for n in names) == 1, names


def test_detect_outside_view_is_bad_input(cli, tmp_path):
    code, _, err = cli("detect", "--ball", "1.5", "5", "--results", tmp_path / "r")
    assert code == 2 and "outside the camera's view" in err and err.count("\n") == 1
    code, _, err = cli("detect", "--ball", "0", "5", "--results", tmp_path / "r")
    assert code == 2 and err.count("\n") == 1
    assert not (tmp_path / "r").exists()  # bad input leaves nothing behind


def test_detect_no_ball_in_photo_exits_10(cli, tmp_path):
    rng = np.random.default_rng(0)
    field = np.full((480, 640, 3), (40, 140, 40), np.uint8)  # a textured pitch, no ball
    for _ in range(40):
        p, q = rng.integers(0, 640, 2), rng.integers(0, 480, 2)
        cv2.line(field, (int(p[0]), int(q[0])), (int(p[1]), int(q[1])), (230, 230, 230), 3)
    grass = field
    photo = tmp_path / "grass.png"
    cv2.imwrite(str(photo), grass)
    code, _, err = cli("detect", "--scene", photo, "--results", tmp_path)
    assert code == 10 and "no ball found" in err and err.count("\n") == 1


def test_detect_unreadable_photo(cli, tmp_path):
    bad = tmp_path / "x.png"
    bad.write_text("not an image")
    code, _, err = cli("detect", "--scene", bad, "--results", tmp_path)
    assert code == 2 and "cannot be read" in err and err.count("\n") == 1


def test_photo_gives_pixels_only_unless_camera_is_given(cli, tmp_path):
    assert cli("detect", "--ball", "1.4", "-0.2", "--results", tmp_path)[0] == 0
    (photo,) = tmp_path.glob("detect-ball-x1.40-y-0.20-r0-orb-*/scene.png")
    code, out, err = cli("detect", "--scene", photo, "--results", tmp_path / "p")
    assert code == 0, err
    assert "centre at pixel" in out and "world position" not in out
    (found,) = (tmp_path / "p").glob("detect-scene-orb-*/detection.json")
    summary = json.loads(found.read_text())
    assert summary["localization"]["world_xyz_m"] is None and summary["scenario"] is None
    # the URDF torso camera: 1.01 m above the ground, 0.09 m ahead, pitched 45 deg down
    code, out, err = cli("detect", "--scene", photo, "--camera-height", "1.01",
                         "--camera-pitch", "45", "--results", tmp_path / "m")
    assert code == 0, err
    (found,) = (tmp_path / "m").glob("detect-scene-orb-*/detection.json")
    world = json.loads(found.read_text())
    x, y, _ = world["localization"]["world_xyz_m"]
    assert abs(x - 1.4) < 0.12 and abs(y + 0.2) < 0.05  # forward offset not given: 0.08 default
