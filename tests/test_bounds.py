"""Runs that could never end or outgrow the machine are refused up front; names and numbers
that would reach the filesystem or the store are checked before any work starts."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from biped_cli.config import resolve
from biped_cli.config.limits import episode_step_cap, epsilon_floor_steps, stay_rule_steps
from biped_cli.errors import ConfigError


def _yaml(tmp_path, text):
    path = tmp_path / "c.yaml"
    path.write_text(text)
    return path


def test_the_thesis_epsilon_floor_is_the_episode_cap():
    # 0.5 * 0.98^k < 1e-5 first at k = 536 (App. D): the figure Case II shows
    assert epsilon_floor_steps(0.5, 0.98, 1e-5) == 536
    assert episode_step_cap(resolve(None), 21) == 536
    assert epsilon_floor_steps(0.5, 1.0, 1e-5) is None
    assert epsilon_floor_steps(0.5, 0.98, 0.0) is None


def test_the_stay_rule_bounds_a_standard_agent():
    # 20 advances, and at most 2 stays before each of the 21 chances to stay
    assert stay_rule_steps(21, 3, (0, 1)) == 62
    cfg = resolve(None, {"agent": {"variant": "standard"}, "run": {"backend": "grid"}})
    assert episode_step_cap(cfg, 21) == 62


@pytest.mark.parametrize("text", [
    "agent: {epsilon_min: 0.0}\ntask: {stay_limit: null}\n",
    "agent: {epsilon_decay: 1.0}\ntask: {stay_limit: null}\n",
    "agent: {variant: standard}\ntask: {stay_limit: null}\n",
])
def test_a_config_where_nothing_ends_an_episode_is_refused(tmp_path, text):
    with pytest.raises(ConfigError, match="nothing ends an episode"):
        resolve(_yaml(tmp_path, text))
    capped = text.replace("stay_limit: null", "stay_limit: null, max_steps: 100")
    assert episode_step_cap(resolve(_yaml(tmp_path, capped)), 21) == 100


def test_max_steps_cuts_an_episode(tmp_path):
    from biped_cli.experiments.single import simulate

    cfg = resolve(_yaml(tmp_path, "run: {backend: grid}\nagent: {epsilon_min: 0.0}\n"
                                  "task: {stay_limit: null, max_steps: 40}\n"))
    records, _, _ = simulate(cfg, "hip", "learning", 3)
    assert records.episodes["iterations"].max() <= 40


def test_huge_runs_and_grids_are_refused_before_they_start(cli, tmp_path):
    code, _, err = cli("learn", "--joint", "hip", "--strides", "1000000", "--backend", "grid",
                       "--results", str(tmp_path / "r"))
    assert code == 2 and "run.max_records" in err and err.count("\n") == 1
    assert not (tmp_path / "r").exists()
    cfg = _yaml(tmp_path, "joints: {hip: {states: 50000000}}\n")
    code, _, err = cli("learn", "--joint", "hip", "--config", str(cfg), "--results",
                       str(tmp_path / "r"))
    assert code == 2 and "states must be in 2..10000" in err
    cfg = _yaml(tmp_path, "run: {backend: grid, max_records: 100000000}\n")
    code, _, err = cli("learn", "--joint", "hip", "--strides", "20000", "--config", str(cfg),
                       "--results", str(tmp_path / "r"))
    assert code == 2 and "10000 a spreadsheet program opens" in err


@pytest.mark.parametrize("text, message", [
    ("joints: {'x/../../../escaped': {start_deg: 0, goal_deg: 9}}\n", "joint name"),
    ("joints: {'.hidden': {start_deg: 0, goal_deg: 9}}\n", "joint name"),
    ("run: {scenario: '../up'}\n", "run.scenario"),
    ("run: {scenario: 'a b'}\n", "run.scenario"),
    ("run: {seed: 9223372036854775807}\n", "run.seed must be in"),
    ("run: {seed: 99999999999999999999}\n", "run.seed is out of range"),
    ("joints: {hip: {start_deg: .nan}}\n", "finite"),
    ("joints: {hip: {goal_deg: .inf}}\n", "finite"),
    ("run: {seed: 1}\nrun: {seed: 2}\n", "duplicate key"),
    ("run: " + "[" * 3000 + "]" * 3000 + "\n", "nested over"),
])
def test_values_that_would_fail_late_are_refused_early(cli, tmp_path, text, message):
    code, out, err = cli("learn", "--joint", "all", "--strides", "2", "--backend", "grid",
                         "--config", str(_yaml(tmp_path, text)),
                         "--results", str(tmp_path / "r"))
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert "Traceback" not in err
    assert not (tmp_path / "r").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml"]  # nothing escaped


@pytest.mark.parametrize("args", [
    ("detect", "--rotation", "nan"),
    ("detect", "--ball", "nan", "0"),
    ("detect", "--ball", "inf", "0"),
    ("detect", "--camera-height", "inf", "--camera-pitch", "10"),
    ("learn", "--joint", "a/b"),
    ("learn", "--joint", "hip", "--seed", "99999999999999999999"),
])
def test_bad_numbers_and_names_on_the_command_line(cli, tmp_path, args):
    code, _, err = cli(*args, "--results", str(tmp_path / "r"))
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("args, message", [
    (("--camera-pitch", "200", "--camera-height", "1"), "--camera-pitch must be in [-89, 89]"),
    (("--camera-pitch", "20", "--camera-height", "-1"), "--camera-height must be > 0"),
])
def test_a_photo_camera_out_of_range_is_refused(cli, tmp_path, args, message):
    photo = next((Path(__file__).parent / "data" / "photos").glob("*.jpg"))
    code, _, err = cli("detect", "--scene", photo, *args, "--results", tmp_path / "r")
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "r").exists()


def test_a_config_that_is_not_a_regular_file_says_so(cli, tmp_path):
    fifo = tmp_path / "c.yaml"
    os.mkfifo(fifo)
    code, _, err = cli("config", "--config", fifo)
    assert code == 2 and "not a regular file" in err and err.count("\n") == 1
