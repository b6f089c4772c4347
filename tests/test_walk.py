"""biped walk: the table-to-stride mapping by hand, one walk end to end, exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest
from openpyxl import load_workbook

from biped_cli.locomotion.gait import THESIS_GAIT, scaled
from biped_cli.locomotion.trajectory import (
    chain,
    joint_grid,
    obtain_tables,
    segment_config,
    segments,
    table_curves,
)


def test_hip_segments_snap_to_the_thesis_grid(config):
    """Hip waypoints -10, -7.5, -15, 10, 15, 10, -10 on the 4.5-deg grid (-45 = state 0):
    -10 and -7.5 -> state 8 (-9), -15 -> 7 (-13.5), 10 -> 12 (9), 15 -> 13 (13.5)."""
    segs = segments(scaled(THESIS_GAIT, 1.6), "hip", joint_grid(config, "hip"))
    assert [(s.start_state, s.end_state) for s in segs] == [
        (8, 8), (8, 7), (7, 12), (12, 13), (13, 12), (12, 8)]
    assert segs[0].holds and not segs[2].holds
    assert segs[2].start_s == pytest.approx(1.6 / 3) and segs[2].end_s == pytest.approx(0.8)


def test_segment_task_keeps_the_grid_step(config):
    """-13.5 -> 9 deg is the thesis task on 6 states, step 4.5; descending is reversed."""
    segs = segments(scaled(THESIS_GAIT, 1.6), "hip", joint_grid(config, "hip"))
    up = segment_config(config, segs[2]).joints["hip"]
    assert (up.start_deg, up.goal_deg, up.states) == (-13.5, 9.0, 6)
    down = segment_config(config, segs[5]).joints["hip"]
    assert (down.start_deg, down.goal_deg, down.states) == (9.0, -9.0, 5)
    assert segment_config(config, segs[2]).run.backend == "grid"


def test_tables_give_the_state_chain_and_are_reused(config, tmp_path):
    pattern = scaled(THESIS_GAIT, 1.6)
    first = obtain_tables(config, pattern, tmp_path / "s.sqlite", legs=("left",))
    assert first.phase == "learning" and first.learned == 14
    again = obtain_tables(config, pattern, tmp_path / "s.sqlite", legs=("left",))
    assert again.phase == "execution" and again.reused == 14 and again.learned == 0
    table = again.tables[("left", "hip", 2)]
    assert [table.angles_deg[s] for s in chain(table)] == [-13.5, -9.0, -4.5, 0.0, 4.5, 9.0]
    curve = table_curves(config, pattern, again)["left"]["hip"]
    t = 1.6 / 3 + np.arange(6) * (1.6 / 6) / 5  # equal time shares of the segment
    assert [round(curve.value(x), 9) for x in t] == [-13.5, -9.0, -4.5, 0.0, 4.5, 9.0]
    dense = [curve.value(x) for x in np.linspace(t[0], t[-1], 200)]
    assert np.all(np.diff(dense) >= -1e-9)  # monotone: PCHIP does not overshoot


def _walk(cli, tmp_path, *extra):
    return cli("walk", "--ball", "1.1", "0", "--results", tmp_path, "-q", *extra)


def test_walk_reaches_the_ball_and_writes_its_folder(cli, tmp_path):
    code, _, err = _walk(cli, tmp_path)
    assert code == 0, err
    (folder,) = tmp_path.glob("walk-tables-sagittal-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "reached" and info["falls"] == 0
    assert 0.05 <= info["stop_gap_m"] <= 0.30
    assert info["phase"] == "learning" and info["guide"] == "sagittal"
    for name in ("Walk.xlsx", "ticks.csv", "walk_progress.png", "walk_joints.png",
                 "walk_footprints.png", "config.yaml", "command.txt"):
        assert (folder / name).is_file()
    sheet = load_workbook(folder / "Walk.xlsx")["Strides"]
    rows = list(sheet.values)
    assert rows[0][0] == "Stride" and len(rows) - 1 == info["strides"]
    # same seed again: the tables are reused and the strides are identical
    first = [r[:2] + r[4:] for r in rows[1:]]
    code, _, err = _walk(cli, tmp_path)
    assert code == 0, err
    info2 = json.loads((folder / "run.json").read_text())
    assert info2["phase"] == "execution"
    again = [r[:2] + r[4:] for r in list(load_workbook(folder / "Walk.xlsx")["Strides"].values)[1:]]
    assert again == first


@pytest.mark.parametrize("ball", [("nan", "0"), ("0.1", "0")])
def test_bad_ball_is_one_line_and_no_folder(cli, tmp_path, ball):
    code, _, err = cli("walk", "--ball", *ball, "--results", tmp_path, "-q")
    assert code == 2 and err.count("\n") == 1 and "error" in err
    assert not list(tmp_path.glob("walk-*"))


@pytest.mark.parametrize("ball", [("-1.5", "0"), ("6", "0")])
def test_unreachable_ball_exit_code(cli, tmp_path, ball):
    code, _, err = cli("walk", "--ball", *ball, "--results", tmp_path, "-q")
    assert code == 22 and err.count("\n") == 1, err
    (folder,) = tmp_path.glob("walk-*")
    assert json.loads((folder / "run.json").read_text())["outcome"] == "unreachable"


GRID = [(0.8, -0.1), (1.35, 0.1), (1.9, 0.0), (2.45, -0.05), (3.0, 0.05)]


def test_walks_on_the_tables_reach_every_ball_of_a_grid(config, tmp_path):
    """Issue 9's bar on a small grid (toe to ball surface 0.8-3.0 m, up to 0.1 m aside, the
    tables trajectory, aiming at the true ball): every walk reached, no fall, the stop gap
    inside walk.stop_band_m, the ball never touched."""
    from biped_cli.experiments.walk import reference
    from biped_cli.locomotion.walking import walk

    assert config.walk.trajectory == "tables"
    ref, slip, _ = reference(config, tmp_path / "lookup.sqlite")
    lo, hi = config.walk.stop_band_m
    r = config.vision.ball_radius_m
    for d, y in GRID:
        x = 0.15 + d + r  # the sole reaches 0.15 m ahead of the ankles at x = 0
        res = walk(config, ref, (x, y), x, slip)
        where = f"ball {d} m ahead, {y:+} m aside"
        assert res.outcome == "reached" and res.falls == 0, where
        assert lo <= res.stop_gap_m <= hi, f"{where}: gap {res.stop_gap_m:.3f} m"
        assert not res.ball_touched and res.ball_moved_m < 1e-3, where
