"""biped walk: the table-to-stride mapping by hand, one walk end to end, exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest
from openpyxl import load_workbook
from PIL import Image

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
    return cli("walk", "--robot", "thesis10",
               "--ball", "1.1", "0", "--results", tmp_path, "-q", *extra)


def test_walk_reaches_the_ball_and_writes_its_folder(cli, tmp_path):
    code, _, err = _walk(cli, tmp_path)
    assert code == 0, err
    (folder,) = tmp_path.glob("walk-tables-sagittal-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "reached" and info["falls"] == 0
    assert 0.05 <= info["stop_gap_m"] <= 0.30
    assert info["phase"] == "learning" and info["guide"] == "sagittal"
    for name in ("Walk.xlsx", "ticks.csv", "walk_progress.png", "walk_joints.png",
                 "walk_footprints.png", "walk.gif", "config.yaml", "command.txt"):
        assert (folder / name).is_file()
    command = (folder / "command.txt").read_text()
    assert command.startswith("biped walk --robot thesis10 --ball 1.1 0")
    with Image.open(folder / "walk.gif") as gif:
        assert gif.n_frames > 10 and gif.size[0] >= 640 and gif.size[0] > gif.size[1]
    t = info["timings_s"]  # the wait for the film's process is timed apart from the walk
    assert t["film_wait_s"] >= 0.0 and t["walk_s"] > 0.0 and "outputs_s" in t
    # the ball per tick (truth), the conventions and the aids stated in run.json (issue 20)
    import pandas as pd

    ticks = pd.read_csv(folder / "ticks.csv")
    assert ticks["ball_x_m"].iloc[0] == pytest.approx(1.1, abs=1e-3)
    assert "+ leaning forward" in info["ticks_csv"]["torso_pitch_deg"]
    assert any("sagittal guide" in a for a in info["aids"]) and info["ranging"] == "camera"
    assert info["tables"]["hand_quantised"] == info["tables"]["count"] == 28
    # re-localized from the live camera at every touchdown while the ball is in view, with the
    # robot's own (odometry) camera pose: close to the truth, not equal to it
    looks = info["looks"]
    assert len(looks) >= info["steps"] - 1 and info["relocalized"] >= len(looks) - 2
    errors = [abs(k["ball_x_est_m"] - 1.1) for k in looks if k["found"]]
    assert max(errors) < 0.1 and min(errors) > 0.0
    sheet = load_workbook(folder / "Walk.xlsx")["Steps"]
    rows = list(sheet.values)
    assert rows[0][0] == "Step" and len(rows) - 1 == info["steps"]
    # same seed again: the tables are reused and the steps are identical
    first = [r[:2] + r[4:] for r in rows[1:]]
    code, _, err = _walk(cli, tmp_path)
    assert code == 0, err
    info2 = json.loads((folder / "run.json").read_text())
    assert info2["phase"] == "execution"
    again = [r[:2] + r[4:] for r in list(load_workbook(folder / "Walk.xlsx")["Steps"].values)[1:]]
    assert again == first
    # the report's chapter-8 section reads the folder back: a verdict per thesis claim
    from biped_cli.report.doc import Table
    from biped_cli.report.walk import WALK_FIG, walk_blocks

    (tmp_path / "rep").mkdir()
    blocks = walk_blocks(tmp_path, tmp_path / "rep")
    verdicts = next(b for b in blocks if isinstance(b, Table))
    assert [row[2].split(";")[0] for row in verdicts.rows] == ["holds", "holds", "holds"]
    assert "quantised gait: in 1 of 1 walks" in verdicts.rows[0][2]
    assert (tmp_path / "rep" / WALK_FIG).is_file()


@pytest.mark.parametrize("ball", [("nan", "0"), ("0.1", "0")])
def test_bad_ball_is_one_line_and_no_folder(cli, tmp_path, ball):
    code, _, err = cli("walk", "--robot", "thesis10", "--ball", *ball, "--results", tmp_path, "-q")
    assert code == 2 and err.count("\n") == 1 and "error" in err
    assert not list(tmp_path.glob("walk-*"))


@pytest.mark.parametrize("ball", [("-1.5", "0"), ("6", "0")])
def test_unreachable_ball_exit_code(cli, tmp_path, ball):
    code, _, err = cli("walk", "--robot", "thesis10", "--ball", *ball, "--results", tmp_path, "-q")
    assert code == 22 and err.count("\n") == 1, err
    (folder,) = tmp_path.glob("walk-*")
    assert json.loads((folder / "run.json").read_text())["outcome"] == "unreachable"


class _BlindEyes:
    """Eyes that expect the ball in view and never find it."""

    def __init__(self):
        self.looks = []

    def look(self, t, hip_x, hip_z, pitch, guess):
        from biped_cli.locomotion.eyes import Look

        look = Look(t, True, False, None, np.zeros((2, 2, 3), np.uint8))
        self.looks.append(look)
        return look

    def close(self):
        pass


def test_a_ball_missed_twice_in_view_is_lost_and_the_robot_stops(config):
    import dataclasses
    from types import SimpleNamespace

    from biped_cli.locomotion.records import StrideRecord
    from biped_cli.locomotion.walking import Watch

    world = SimpleNamespace(
        sim_time_s=1.0, joint_angles_rad=lambda: {f"{s}_{j}": 0.0 for s in ("left", "right")
                                                  for j in ("hip_pitch", "knee_pitch",
                                                            "ankle_pitch")},
        torso_pitch=lambda: (0.0, 0.0),
        geometry=SimpleNamespace(thigh_m=0.38, shank_m=0.38, foot_height_m=0.1))
    ctl = SimpleNamespace(stage="walk", target=1.5, odo=SimpleNamespace(
        ankle={"left": 0.3, "right": 0.1}, toe_x=0.45))
    ctl.aim = lambda x: setattr(ctl, "target", x)
    task = SimpleNamespace(world=world, ctl=ctl, strides=[StrideRecord(0, "left", 0.0)])
    # no film: its frames are drawn by a process of their own, from a real world
    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, gif_fps=0.0))
    watch = Watch(config, task, None)
    watch.eyes = _BlindEyes()
    for k in (1, 2):
        task.strides.append(StrideRecord(k, "right", float(k)))
        watch.after_tick()
        assert watch.lost is (k == 2)
    assert ctl.target == 0.45  # aims where it stands: the next step is the last
    assert [s.ball_found for s in task.strides[:-1]] == [False, False]


GRID = [(0.8, -0.1), (1.35, 0.1), (1.9, 0.0), (2.45, -0.05), (3.0, 0.05)]


def test_the_controller_aimed_at_the_true_ball_reaches_every_ball_of_a_grid(tmp_path):
    """A controller test, not the mission: issue 9's bar on a small grid (toe to ball surface
    0.8-3.0 m, up to 0.1 m aside, the tables trajectory, aiming at the true ball): every walk
    reached, no fall, the stop gap inside walk.stop_band_m, the ball never touched."""
    from biped_cli.config import resolve
    from biped_cli.experiments.walk import reference
    from biped_cli.locomotion.walking import walk

    # no film: the walks here are scored, never watched (the film is test_walk_reaches_...'s)
    config = resolve(None, {"run": {"backend": "grid"},
                            "walk": {"robot": "thesis10", "gif_fps": 0.0}})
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


def test_a_walk_that_pushes_the_ball_is_missed_not_reached(cli, tmp_path):
    """The continuous gait's swing reaches past its landing point: at this ball it pushes the
    ball away before the stop. The robot stands, but it has not stopped in front of the ball."""
    no_film = tmp_path / "no-film.yaml"  # the film is not what this walk is about
    no_film.write_text("walk:\n  gif_fps: 0\n")
    code, _, err = cli("walk", "--robot", "thesis10",
                       "--ball", "1.99", "0.05", "--trajectory", "gait",
                       "--results", tmp_path / "r", "--config", no_film, "-q")
    assert code == 23 and err.count("\n") == 1 and "pushed" in err, err
    (folder,) = (tmp_path / "r").glob("walk-gait-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "missed" and info["ball_touched"] and info["ball_moved_m"] > 0.01
