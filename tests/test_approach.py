"""The approach to the ball learned on the free walker (issue 17): the task, the agents with n
actions, the store, the learning and execution phases end to end (few episodes), and Gym."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from openpyxl import load_workbook

from biped_cli.config import resolve
from biped_cli.experiments.approachwalk import stored_table, task_fingerprint
from biped_cli.learning.agent import AGENTS
from biped_cli.learning.approach import LEG, TASK, ApproachTask, rule_action
from biped_cli.learning.lookup import from_learning
from biped_cli.learning.store import Key, LookupStore

BALL = ("1.0", "0.1")  # a short walk: the hand-over comes at the first touchdowns
EPISODES = "2"


def test_states_bin_the_remaining_distance_with_open_ends():
    t = ApproachTask()
    assert t.n_states == 18 and t.n_actions == 5 and t.stop == 0
    assert t.state(-1.0) == 0 and t.state(math.nan) == 0 and t.state(5.0) == t.n_states - 1
    assert t.state(t.low_m + 1e-9) == 1 and t.state(0.0) == 4  # -0.14..: 0 is in the 4th bin
    assert t.state(-0.019) == t.state(0.019) == 4  # the bin at the aim: half a bin either side
    assert t.state(0.021) == 5 and t.state(-0.021) == 3
    c = t.centres_m()
    assert len(c) == t.n_states and np.all(np.diff(c) > 0)
    assert all(t.state(float(v)) == k for k, v in enumerate(c))
    assert t.action_values == (0, 180, 140, 100, 60) and t.label(0) == "stop"
    assert [t.step_m(a) for a in range(5)] == [0.0, 0.18, 0.14, 0.10, 0.06]
    assert all(t.step_m(t.step_action(i)) == s for i, s in enumerate(t.steps_m))


def test_the_reward_is_the_thesis_shape_at_the_true_gap():
    t = ApproachTask()
    assert t.reward(0.175, 0.175, 0.99) == 1.0
    assert t.reward(0.215, 0.175, 0.99) == pytest.approx(math.exp(-0.99))
    assert t.reward(0.095, 0.175, 0.99) == pytest.approx(math.exp(-1.98))


def test_the_rule_stops_at_the_aim_and_never_steps_past_it():
    t = ApproachTask()
    assert rule_action(t, 0.0) == t.stop and rule_action(t, -0.2) == t.stop
    assert t.step_m(rule_action(t, 0.5)) == 0.18  # far: the longest step
    assert t.step_m(rule_action(t, 0.11)) == 0.10 and t.step_m(rule_action(t, 0.05)) == 0.06


@pytest.mark.parametrize("variant", sorted(AGENTS))
def test_every_agent_takes_n_actions_and_a_terminal_move(variant):
    cfg = resolve(None, {"agent": {"variant": variant}}).agent
    agent = AGENTS[variant](4, 5, cfg, np.random.default_rng(0))
    agent.update(1, 4, 1.0, None)  # a terminal move: nothing ahead
    assert agent.q[1][4] == pytest.approx(cfg.alpha)
    agent.q[2] = [0.0, 0.0, 0.0, 3.0, 0.0]
    agent.update(0, 2, 0.0, 2)
    assert agent.q[0][2] == pytest.approx(cfg.alpha * cfg.gamma * 3.0)
    picks = {agent.select(0, 0.0, False)[0] for _ in range(300)}  # always explore
    assert picks == set(range(5))


def test_a_stored_table_of_another_shape_or_damaged_is_learned_again(tmp_path):
    t = ApproachTask(episodes=2)
    store = LookupStore(tmp_path / "s.sqlite")
    key = Key("ball_x1.00_y0.00", TASK, LEG, task_fingerprint(resolve(None), t))
    q = np.zeros((t.n_states, t.n_actions))
    q[3, 4] = 0.5
    store.save(key, 2, from_learning(q, {}, t.centres_m()), 0, "run")
    assert stored_table(store, key, t, 2, 0).optimal_action[3] == 4
    assert stored_table(store, key, t, 2, 1) is None  # another seed's table is not used
    small = from_learning(np.zeros((3, 5)), {}, [0.0, 0.1, 0.2])
    store.save(key, 2, small, 0, "run")
    assert stored_table(store, key, t, 2, 0) is None
    import sqlite3

    with sqlite3.connect(store.path) as con:  # a Q row that is not numbers: damaged
        con.execute("UPDATE lookup_states SET q_json='[\"x\"]' WHERE state=0")
    assert stored_table(store, key, t, 2, 0) is None


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    """``biped learn --task approach`` (2 episodes), then ``biped walk`` reusing its table."""
    from biped_cli.cli.main import main

    res = tmp_path_factory.mktemp("approach")
    assert main(["learn", "--task", "approach", "--ball", *BALL, "--strides", EPISODES,
                 "--results", str(res), "-q"]) == 0
    code = main(["walk", "--robot", "biped12", "--ball", *BALL, "--approach", "learned",
                 "--approach-episodes", EPISODES, "--results", str(res), "-q"])
    (learn_dir,) = res.glob("learn-approach-*")
    (walk_dir,) = res.glob("walk-biped12-none-approach-*")
    return res, learn_dir, code, json.loads((walk_dir / "run.json").read_text()), walk_dir


def test_learning_writes_the_thesis_workbooks_and_plots(learned):
    _, folder, _, _, _ = learned
    info = json.loads((folder / "run.json").read_text())
    assert info["task"] == "approach" and info["strides"] == 2
    assert sum(info["episodes_ended"].values()) == 2
    for name in ("Intermediate", "Final", "Graph"):
        assert (folder / f"{name}_APPROACH_learning_2.xlsx").is_file()
    for name in ("iterations.png", "random_reward.png", "total_time.png", "steps.csv"):
        assert (folder / name).is_file()
    final = load_workbook(folder / "Final_APPROACH_learning_2.xlsx")
    head = [c.value for c in final["Episode 1"][1]]
    assert head[:9] == ["Iterations", "Mean Random", "Total Reward", "Total Time", "Q(:,1)",
                        "Q(:,2)", "Q(:,3)", "Q(:,4)", "Q(:,5)"]
    graph = list(load_workbook(folder / "Graph_APPROACH_learning_2.xlsx")["Graph"].values)
    assert [r[0] for r in graph[1:]] == [1, 2]
    inter = list(load_workbook(folder / "Intermediate_APPROACH_learning_2.xlsx")
                 ["Episode 1"].values)
    assert inter[0][:2] == ("Random Number", "Current Action")
    assert {r[1] for r in inter[1:]} <= {180, 140, 100, 60, 0}


def test_the_walk_reuses_the_stored_table_and_says_so(learned):
    _, _, code, info, folder = learned
    assert info["approach"] == "reused" and info["phase"] == "execution"
    assert info["stop_aim_m"] == pytest.approx(0.175) and "stop_gap_m" in info
    assert info["approach_decisions"] and info["approach_episodes"] == 2
    assert code == {"reached": 0, "fell": 20, "missed": 23}[info["outcome"]]
    assert (folder / "approach-execution" / "Final_APPROACH_execution_1.xlsx").is_file()
    assert not (folder / "approach-learning").exists()


def test_same_seed_same_table_and_same_walk(learned, tmp_path):
    """A walk with an empty store learns the table itself: the same table as ``learn``'s,
    and the same walk as the one that reused it."""
    from biped_cli.cli.main import main

    res, learn_dir, _, reused, _ = learned
    main(["walk", "--robot", "biped12", "--ball", *BALL, "--approach", "learned",
          "--approach-episodes", EPISODES, "--results", str(tmp_path), "-q"])
    (folder,) = tmp_path.glob("walk-biped12-none-approach-*")
    info = json.loads((folder / "run.json").read_text())
    assert info["approach"] == "learned" and info["phase"] == "learning"
    assert (folder / "approach-learning" / "Graph_APPROACH_learning_2.xlsx").is_file()
    assert info["stop_gap_m"] == reused["stop_gap_m"]
    assert info["approach_decisions"] == reused["approach_decisions"]
    mine, theirs = (LookupStore(p / "lookup.sqlite").keys() for p in (tmp_path, res))
    assert [k["fingerprint"] for k in mine] == [k["fingerprint"] for k in theirs]
    t = ApproachTask(episodes=2)
    key = Key(mine[0]["scenario"], TASK, LEG, mine[0]["fingerprint"])
    a = stored_table(LookupStore(tmp_path / "lookup.sqlite"), key, t, 2, 0)
    b = stored_table(LookupStore(res / "lookup.sqlite"), key, t, 2, 0)
    assert np.array_equal(a.q, b.q)
    import pandas as pd

    from biped_cli.learning.columns import TIMING_COLUMNS

    steps = [pd.read_csv(d / "steps.csv").drop(columns=list(TIMING_COLUMNS), errors="ignore")
             for d in (folder / "approach-learning", learn_dir)]
    assert len(steps[0]) >= 2 and steps[0].equals(steps[1])  # the same draws, moves, rewards
    # the same walk again reuses the table and replaces the folder, keeping the learning
    main(["walk", "--robot", "biped12", "--ball", *BALL, "--approach", "learned",
          "--approach-episodes", EPISODES, "--results", str(tmp_path), "-q"])
    again = json.loads((folder / "run.json").read_text())
    assert again["approach"] == "reused" and again["approach_learning_kept"] is True
    kept = pd.read_csv(folder / "approach-learning" / "steps.csv")
    assert kept.drop(columns=list(TIMING_COLUMNS), errors="ignore").equals(steps[0])


@pytest.mark.parametrize("args, message", [
    (["walk", "--robot", "thesis10", "--ball", "1.5", "0", "--approach", "rule"],
     "--robot biped12"),
    (["walk", "--robot", "biped12", "--ball", "1.5", "0", "--approach", "maybe"],
     "--approach must be"),
    (["walk", "--robot", "biped12", "--ball", "1.5", "0", "--approach", "learned", "--push",
      "5"], "--approach rule"),
    (["learn", "--task", "approach", "--strides", "2"], "needs --ball"),
    (["learn", "--task", "elbow", "--ball", "1", "0"], "--task must be"),
    (["learn", "--strides", "2"], "--joint"),
    (["learn", "--task", "approach", "--joint", "hip", "--ball", "1", "0"], "drop --joint"),
])
def test_bad_asks_are_one_line_and_exit_2(cli, tmp_path, args, message):
    code, _, err = cli(*args, "--results", tmp_path)
    assert code == 2 and message in err and "Traceback" not in err
    assert not list(tmp_path.glob("walk-*")) and not list(tmp_path.glob("learn-*"))


def test_gymnasium_approach_passes_check_env():
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    import biped_cli.envs  # noqa: F401  (registers the ids)
    from biped_cli.envs.registration import APPROACH_BOX_ID, APPROACH_ID

    env = gymnasium.make(APPROACH_ID, ball=(1.0, 0.1), seed=0, render_mode="rgb_array")
    try:
        assert env.action_space.n == 5 and env.observation_space.shape == (9,)
        check_env(env.unwrapped)
        obs, _ = env.reset(seed=3)
        assert 0.0 < obs[0] <= 0.8 and env.render().ndim == 3
        obs, reward, term, trunc, info = env.step(0)  # stop at once: short of the aim
        assert term and not trunc and info["ended"] in ("stopped", "fell")
        assert reward < 0.01  # stopped some 0.3 m short
    finally:
        env.close()
    box = gymnasium.make(APPROACH_BOX_ID, ball=(1.0, 0.1), seed=0)
    try:
        assert box.action_space.shape == (1,) and box.action_space.high[0] == 0.18
        box.reset(seed=1)
        obs, *_ = box.step(np.array([0.1]))
        assert box.observation_space.contains(obs)
    finally:
        box.close()


def test_an_episode_carries_its_reward_back_along_its_whole_path():
    """Backward replay: the moves are updated at the episode's end, last first, so the stop's
    reward reaches the step before it in the same episode (hand-computed values)."""
    import dataclasses
    import time

    from biped_cli.experiments.approach import _Learner
    from biped_cli.learning.agent import make_agent
    from biped_cli.learning.records import StepLog

    t = ApproachTask()
    cfg = dataclasses.replace(resolve(None).agent, alpha=0.5, gamma=0.9)
    agent = make_agent(t.n_states, t.n_actions, cfg, np.random.default_rng(0))
    agent.q[6][1] = 0.01  # at this state the greedy move is the long step
    agent.begin_episode()
    learner = _Learner(agent, StepLog(t.centres_m(), t.action_values), t, 1, True, True,
                       time.perf_counter)  # the last episode: it exploits
    assert learner(6, 0.2) == 1
    assert learner(4, 0.01) == t.stop  # untried: ties go to the stop
    assert agent.q[6][1] == 0.01  # nothing is updated before the episode has ended
    learner.finish(0.8)
    assert agent.q[4][t.stop] == pytest.approx(0.5 * 0.8)
    assert agent.q[6][1] == pytest.approx(0.01 + 0.5 * (0.9 * 0.4 - 0.01))


def test_the_free_walk_learns_its_approach_by_default_and_a_push_walks_the_rule():
    from biped_cli.errors import ConfigError
    from biped_cli.experiments.approachwalk import approach_of

    free = resolve(None, {"walk": {"robot": "biped12"}})
    thesis = resolve(None, {"walk": {"robot": "thesis10"}})
    assert approach_of(free, None) == "learned"
    assert approach_of(free, None, 5.0) == "rule"
    assert approach_of(free, "rule") == "rule"
    assert approach_of(thesis, None) == "rule"
    with pytest.raises(ConfigError, match="add --robot biped12"):
        approach_of(thesis, "learned")
