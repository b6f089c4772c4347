"""biped walk without the guide (it falls: no ankle roll) and with --kick, end to end."""

from __future__ import annotations

import json

import pandas as pd
from openpyxl import load_workbook

FILES = ("Walk.xlsx", "ticks.csv", "walk_progress.png", "walk_joints.png",
         "walk_footprints.png", "walk.gif", "config.yaml", "command.txt", "run.json")


def test_without_the_guide_the_robot_falls_and_says_after_how_many_steps(cli, tmp_path):
    sparse = tmp_path / "film-1fps.yaml"  # a film of 1 frame/s shows walk.gif is written
    sparse.write_text("walk:\n  gif_fps: 1\n")
    code, out, err = cli("walk", "--robot", "thesis10", "--ball", "1.5", "0", "--guide", "none",
                         "--results", tmp_path / "r", "--config", sparse)
    assert code == 20, err
    (folder,) = (tmp_path / "r").glob("walk-tables-none-*")
    assert all((folder / name).is_file() for name in FILES)  # complete, whatever the outcome
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "fell" and info["falls"] == 1 and info["guide"] == "none"
    assert "sideways" in info["fall_reason"]  # no ankle roll: it tips over to one side
    rows = list(load_workbook(folder / "Walk.xlsx")["Steps"].values)
    fell = rows[0].index("Fell")
    landed = [r for r in rows[1:] if not r[fell]]
    assert info["steps"] == len(landed) >= 1  # the steps before the fall
    assert info["fell_in_step"] == info["steps"] and rows[-1][fell]
    assert f"after {info['steps']} steps" in err and info["fall_reason"] in err


def test_kick_after_a_reached_stop_rolls_the_ball(cli, tmp_path):
    no_film = tmp_path / "no-film.yaml"  # the kick is scored from run.json and ticks.csv
    no_film.write_text("walk:\n  gif_fps: 0\n")
    code, out, err = cli("walk", "--robot", "thesis10", "--ball", "1.1", "0", "--kick",
                         "--results", tmp_path / "r", "--config", no_film)
    assert code == 0, err
    (folder,) = (tmp_path / "r").glob("walk-tables-sagittal-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "reached" and 0.05 <= info["stop_gap_m"] <= 0.30
    assert not info["ball_touched"]  # the stop is scored before the kick
    kick = info["kick"]
    assert kick["touched"] and not kick["fell"] and info["kick_fell"] is False
    assert info["kick_roll_m"] == kick["roll_m"] > 0.5 and info["falls"] == 0
    assert f"rolled {kick['roll_m']:.2f} m" in out and "stayed up" in out
    ticks = pd.read_csv(folder / "ticks.csv")
    assert (ticks["stage"] == "kick").any()  # ticks.csv names the stage
