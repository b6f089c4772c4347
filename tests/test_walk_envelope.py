"""The guided walk's envelope (issue 20 item 10): the configured limits are what works, each
refusal names its real cause with the numbers, and `--ball`'s help gives the range."""

from __future__ import annotations

import json
import re

import pytest

from biped_cli.config.walk import WalkConfig

NO_FILM = "walk:\n  gif_fps: 0\n"


def _walk(cli, tmp_path, x, y="0"):
    cfg = tmp_path / "no-film.yaml"
    cfg.write_text(NO_FILM)
    return cli("walk", "--robot", "thesis10",
               "--ball", str(x), str(y), "--results", tmp_path / "r", "--config", cfg,
               "-q")


@pytest.mark.parametrize(("x", "y", "why"), [
    (0.3, 0, "the ball is too near: 0.30 m is nearer than walk.min_range_m = 0.7 m"),
    (0.4, 0, "the ball is too near: 0.40 m is nearer than walk.min_range_m = 0.7 m"),
    (0.65, 0, "the ball is too near: 0.65 m is nearer than walk.min_range_m = 0.7 m"),
    (3.4, 0, "the ball is too far: 3.40 m ahead is beyond walk.max_range_m = 3.3 m"),
    (6, 0, "the ball is too far: 6.00 m ahead is beyond walk.max_range_m = 3.3 m"),
    (1.5, 0.3, "the ball is too far aside: +0.30 m is beyond walk.max_lateral_m = 0.15 m"),
    (-1.5, 0, "the ball is behind the robot (x=-1.50 m)"),
])
def test_each_refusal_names_its_cause_with_the_numbers(cli, tmp_path, x, y, why):
    code, _, err = _walk(cli, tmp_path, x, y)
    assert code == 22 and err.count("\n") == 1, err
    assert why in err
    (folder,) = (tmp_path / "r").glob("walk-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "unreachable" and info["reason"] == why


def test_the_configured_envelope_is_the_measured_one():
    w = WalkConfig()
    assert (w.min_range_m, w.max_range_m, w.max_lateral_m) == (0.7, 3.3, 0.15)


@pytest.mark.parametrize("x", [0.7, 3.3])
def test_the_walk_reaches_the_ball_at_both_edges(cli, tmp_path, x):
    """The whole mission with vision at the envelope's two ends: 0.6 m walks into the ball
    and at 3.4 m the camera finds none (docs/walk.md), so 0.7 and 3.3 m must reach it."""
    code, _, err = _walk(cli, tmp_path, x)
    assert code == 0, err
    (folder,) = (tmp_path / "r").glob("walk-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["outcome"] == "reached" and info["falls"] == 0 and not info["ball_touched"]


def test_the_balls_help_gives_the_range_and_says_required_once(cli):
    code, out, _ = cli("walk", "--help")
    assert code == 0
    text = re.sub(r"\s+", " ", out)
    assert "sets out for a ball 0.7-3.3 m ahead and at most 0.15 m aside" in text
    assert text.count("[required]") == 1
