"""`biped reproduce --study approach` and the report's approach section (issue 17 item 5): the
plan, a small study through the CLI (one near ball, two learning episodes), resume, the
report's section and figures, and the section's figures from hand-made records."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from biped_cli.experiments.approachstudy import POSITIONS, positions
from biped_cli.experiments.sweep import SweepOptions, plan
from biped_cli.learning.approach import ApproachTask
from biped_cli.report.approach import near_choices, on_aim, reward, rule_steps, split
from biped_cli.report.approach_figures import _smooth
from biped_cli.report.walk_record import problem


def test_the_held_out_balls_are_near_first_and_the_same_whatever_n():
    grid = positions()
    assert len(grid) == POSITIONS == 20
    dist = [math.hypot(*p) for p in grid]
    assert all(0.7 <= d <= 1.0 for d in dist[:4]) and all(1.0 <= d <= 4.0 for d in dist[4:])
    assert all(abs(math.degrees(math.atan2(y, x))) <= 40 for x, y in grid)
    assert positions(3) == grid[:3]


def test_the_plan_pairs_the_rule_and_the_learned_walk_of_each_ball_and_seed(config):
    tasks = plan(config, SweepOptions(results=Path("r"), seeds=5, study="approach",
                                      walk_positions=3, approach_episodes=7))
    assert len(tasks) == 15
    assert all([s.approach for s in t] == ["rule", "learned"] for t in tasks)
    specs = [s for t in tasks for s in t]
    assert len({s.folder for s in specs}) == 30 and len({s.store for s in specs}) == 15
    assert all(s.free and s.config.walk.robot == "biped12" for s in specs)
    learned = [s for s in specs if s.approach == "learned"]
    assert all(s.approach_episodes == 7 and "-approach-e7-" in s.folder.name for s in learned)
    assert {s.folder.parent.name for s in specs} == {f"seed-{k:02d}" for k in range(5)}


def _walk(gap, seed=0, xy=(1.0, 0.0), approach="learned", **kw):
    return {"robot": "biped12", "approach": approach, "seed": seed, "ball_xy_m": list(xy),
            "outcome": "reached" if 0.05 <= gap <= 0.30 else "missed", "stop_gap_m": gap,
            "stop_aim_m": 0.175, "stop_band_m": [0.05, 0.30], "falls": 0,
            "ball_touched": False, "ball_moved_m": 0.0, **kw}


def test_the_sections_figures_are_what_the_walks_say():
    learned = [_walk(0.18), _walk(0.24, seed=1), _walk(0.18, seed=2)]
    rule = [_walk(0.17, approach="rule"), _walk(0.17, seed=5, approach="rule")]
    got_l, got_r = split(learned + rule)
    assert got_l == learned and got_r == rule[:1]  # only the rule walks of the same ball, seed
    assert [on_aim(w) for w in learned] == [True, False, True]  # 0.065 m off: not on the aim
    assert reward(learned[0], 0.04, 0.99) == pytest.approx(math.exp(-0.99 * 0.005 / 0.04))
    assert reward(_walk(0.18, falls=1), 0.04, 0.99) == 0.0
    t = ApproachTask()
    dec = [{"remaining_m": 0.2, "action": "step 0.18 m"}, {"remaining_m": 0.01,
                                                          "action": "stop"},
           {"remaining_m": 0.5, "action": "step 0.18 m"}]  # not near: left out
    picks, same, n = near_choices([{"approach_decisions": dec}], t)
    assert picks == {"step 0.18 m": 1, "stop": 1} and (same, n) == (2, 2)
    assert np.allclose(rule_steps([{"approach_remaining_m": [0.5, 0.29, 0.11, 0.0]}]),
                       [0.18, 0.11])
    assert np.allclose(_smooth(np.array([[1.0, 3.0, 5.0, 7.0, 9.0, 11.0]])),
                       [[1, 2, 3, 4, 5, 7]])  # a trailing mean of 5


def test_a_walk_whose_approach_keys_are_damaged_is_not_reported():
    good = _walk(0.18, approach_decisions=[{"remaining_m": 0.1, "action": "stop"}], steps=3,
                 trajectory="free walker", guide="none")
    assert problem({**good, "approach": "maybe"}) is not None
    assert problem({**good, "approach_decisions": [{"remaining_m": "x"}]}) is not None
    assert problem({**good, "approach_remaining_m": [0.1, None]}) is not None
    assert problem({**good, "approach_learning_s": -1}) is not None


def test_a_small_approach_study_runs_resumes_and_is_reported(cli, tmp_path):
    args = ("reproduce", "--study", "approach", "--walk-positions", "1",
            "--approach-episodes", "2", "--jobs", "1", "--no-report", "--results", tmp_path)
    code, out, err = cli(*args)
    assert code == 0, err
    assert "2 runs: 2 ran, 0 already complete" in out
    infos = {i["approach"]: i for i in (json.loads(p.read_text())
                                        for p in tmp_path.glob("seed-00/walk-*/run.json"))}
    assert set(infos) == {"rule", "learned"}
    assert infos["learned"]["approach_episodes"] == 2
    assert infos["rule"]["approach_remaining_m"]  # the rule's last touchdowns, for the report
    assert infos["rule"]["ball_xy_m"] == infos["learned"]["ball_xy_m"]
    code, out, err = cli(*args)  # resume: everything is complete
    assert code == 0 and "2 runs: 0 ran, 2 already complete" in out, err
    code, out, err = cli("report", "--results", tmp_path)
    assert code == 0, err
    report = tmp_path / "report"
    md = (report / "report.md").read_text()
    assert "The approach, learned" in md
    assert "reaching the object using the Reinforcement learning algorithm" in md
    assert "| hand rule | 1 |" in md and "| learned | 1 |" in md
    for fig in ("fig_ch8_approach_learning.png", "fig_ch8_approach_gaps.png",
                "fig_ch8_approach_steps.png"):
        assert (report / fig).is_file() and fig in md
