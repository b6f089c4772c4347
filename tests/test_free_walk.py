"""biped walk --robot biped12: the free walk end to end, its determinism, and physics saying
no (the balance terms off, a push too hard)."""

from __future__ import annotations

import dataclasses
import json

import pytest
from openpyxl import load_workbook

from biped_cli.config import resolve
from biped_cli.locomotion.freemission import free_walk


def _walk(cli, results, *extra):
    return cli("walk", "--robot", "biped12", "--approach", "rule", "--results", results, "-q",
               *extra)


@pytest.fixture(scope="module")
def walked(tmp_path_factory):
    """One free walk to a ball 1.2 m ahead, 0.3 m to the left, through the CLI."""
    from biped_cli.cli.main import main

    results = tmp_path_factory.mktemp("free")
    code = main(["walk", "--robot", "biped12", "--approach", "rule", "--ball", "1.2", "0.3",
                 "--results", str(results), "-q"])
    (folder,) = results.glob("walk-biped12-none-*")
    return code, folder, json.loads((folder / "run.json").read_text())


def test_free_walk_reaches_the_ball_facing_it(walked):
    code, folder, info = walked
    assert code == 0, info
    assert info["outcome"] == "reached" and info["falls"] == 0 and info["robot"] == "biped12"
    assert info["guide"] == "none" and not info["ball_touched"]
    lo, hi = info["stop_band_m"]
    assert lo <= info["stop_gap_m"] <= hi and abs(info["heading_error_deg"]) <= 10.0
    assert info["push"] is None and info["stop_aim_m"] == pytest.approx(0.175)
    # it looked at the start and at every touchdown while walking, with its own pose
    looks = info["looks"]
    assert looks[0]["found"] and len(looks) >= info["steps"] - 1
    assert info["ranging"] == "camera" and any("camera model" in a for a in info["aids"])
    errors = [abs(k["range_error_m"]) for k in looks if k["found"]]
    assert max(errors) < 0.1  # monocular ranging from the robot's own pose


def test_free_walk_writes_every_output(walked):
    _, folder, info = walked
    for name in ("Walk.xlsx", "ticks.csv", "walk_progress.png", "walk_footprints.png",
                 "walk_zmp.png", "walk.gif", "config.yaml", "command.txt"):
        assert (folder / name).is_file(), name
    wb = load_workbook(folder / "Walk.xlsx")
    rows = list(wb["Steps"].values)
    assert rows[0][0] == "Step" and len(rows) - 1 == info["steps"]
    assert wb["Steps"].freeze_panes == "A2"
    run = dict(list(wb["Run"].values)[1:])
    assert run["outcome"] == "reached" and run["robot"] == "biped12"
    header = (folder / "ticks.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["stage", "t_s"] and "ball_x_m" in header
    assert "q_left_ankle_roll_deg" in header


def test_same_seed_same_walk(walked):
    """The mission again with the same seed (no files): the same steps and the same stop."""
    _, _, info = walked
    config = resolve(None, {"walk": {"robot": "biped12"}})
    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, gif_fps=0.0))
    from biped_cli.experiments.detection import load_reference

    again = free_walk(config, (1.2, 0.3), load_reference(config.vision))
    assert again.stop_gap_m == pytest.approx(info["stop_gap_m"], abs=1e-12)
    assert len(again.strides) == info["steps"]


def test_without_its_balance_terms_the_free_walker_falls(cli, tmp_path):
    """Physics says no: no CoM servo and no ankle levelling, and the robot falls (exit 20)
    with a complete folder that says so."""
    cfg = tmp_path / "off.yaml"
    cfg.write_text("free:\n  com_p: 0.0\n  com_d: 0.0\n  ankle_level_gain: 0.0\n"
                   "  step_adjust_gain: 0.0\n")
    code, _, err = _walk(cli, tmp_path, "--ball", "2.5", "0", "--config", cfg)
    assert code == 20, err
    (folder,) = tmp_path.glob("walk-biped12-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "fell" and info["falls"] == 1 and info["fall_reason"]


def test_a_hard_push_is_recorded_and_topples_it(cli, tmp_path):
    code, _, err = _walk(cli, tmp_path, "--ball", "2.5", "0", "--push", "40", "--seed", "3")
    assert code == 20, err
    (folder,) = tmp_path.glob("walk-biped12-*")
    push = json.loads((folder / "run.json").read_text())["push"]
    assert push["impulse_ns"] == 40 and push["duration_s"] == 0.1
    assert 0 <= push["direction_deg"] < 360 and push["time_s"] > 1.0


def test_push_and_guide_need_the_right_robot(cli, tmp_path):
    code, _, err = cli("walk", "--robot", "thesis10",
                       "--ball", "1.5", "0", "--push", "5", "--results", tmp_path)
    assert code == 2 and "--robot biped12" in err
    code, _, err = _walk(cli, tmp_path, "--ball", "1.5", "0", "--guide", "sagittal")
    assert code == 2 and "biped12 balances itself" in err
    assert not list(tmp_path.glob("walk-*"))


def test_the_report_shows_the_free_walk(walked, tmp_path):
    """The chapter-8 section reads the free walk back (a record of its own schema)."""
    from biped_cli.report.doc import Table
    from biped_cli.report.walk import walk_blocks

    _, folder, info = walked
    damaged: list = []
    blocks = walk_blocks(folder.parent, tmp_path, damaged)
    assert damaged == []
    (table,) = [b for b in blocks if isinstance(b, Table) and b.header[0] == "walks"]
    assert table.rows[0][:3] == ("1", "1", "0") and "beyond the thesis" in table.caption


def test_the_thesis_walks_ticks_read_as_plain_csv(tmp_path):
    """ticks.csv of the guided walk: a header row, stage names, no comment line (issue 20.7)."""
    import numpy as np
    import pandas as pd

    from biped_cli.locomotion.protocol import Outcome
    from biped_cli.locomotion.records import STAGES, TICK_FIELDS, WalkResult
    from biped_cli.outputs.walk import write_ticks

    n = 8
    ticks = {name: np.arange(n, dtype=float) for name in TICK_FIELDS}
    ticks["stage"] = np.array([STAGES[s] for s in ("stand", "walk", "walk", "stop",
                                                    "still", "still", "kick", "kick")], float)
    result = WalkResult(Outcome.REACHED, None, [], ticks, 0.1, 1.0, 0.0, False, 0.0, 1.0, 1.0)
    write_ticks(tmp_path / "ticks.csv", result, {"guide": "sagittal"}, 2)
    df = pd.read_csv(tmp_path / "ticks.csv")
    assert list(df.columns) == list(TICK_FIELDS)
    assert list(df["stage"]) == ["stand", "walk", "still", "kick"]
    assert df["t_s"].tolist() == [0.0, 2.0, 4.0, 6.0]
