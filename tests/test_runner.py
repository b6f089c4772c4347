"""The learning and execution loops: counting, persistence, determinism, thesis Table 9.10."""

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT

from biped_cli.config import resolve
from biped_cli.envs import make_env
from biped_cli.learning.records import TIMING_COLUMNS
from biped_cli.learning.runner import Rngs, execute, learn


def run_learning(config, joint="hip", episodes=200, seed=0):
    return learn(make_env(config, joint), config, episodes, Rngs.from_seed(seed, joint))


def test_goal_transition_is_not_counted_and_not_updated(config):
    res = run_learning(config, episodes=3)
    steps = res.records.steps
    for ep, g in steps.groupby("episode"):
        assert list(g["counted"])[:-1] == [True] * (len(g) - 1)
        assert not g["counted"].iloc[-1]
        assert g["next_state"].iloc[-1] == 20
        assert res.records.episodes.set_index("episode").loc[ep, "iterations"] == len(g) - 1
    # the goal transition from state 19 is never updated: Q(20, :) stays zero (1-based 21)
    assert res.table.q[20].tolist() == [0.0, 0.0]


def test_minimum_iterations_is_19(config):
    res = run_learning(config)
    assert res.records.episodes["iterations"].min() >= 19


def test_q_table_persists_across_episodes(config):
    res = run_learning(config, episodes=5)
    q = res.records.q
    # the table after episode 1 is where episode 2 starts: values only grow from it here
    assert np.count_nonzero(q[0]) > 0
    assert np.all(q[1][q[0] > 0] > 0)


def test_epsilon_column_is_after_the_decay(config):
    steps = run_learning(config, episodes=1).records.steps
    counted = steps[steps["counted"]]
    np.testing.assert_allclose(counted["epsilon"], 0.5 * 0.98 ** np.arange(1, len(counted) + 1))


def test_last_episode_exploits_only(config):
    steps = run_learning(config, episodes=20).records.steps
    assert not steps.loc[steps["episode"] == 20, "explored"].any()


def test_table_9_10_converged_hip_values(config):
    """Thesis Table 9.10: after 200 episodes Q(20,1) = 3.715767, Q(19,2) = 3.482259 (1-based)."""
    for seed in range(5):
        q = run_learning(config, seed=seed).table.q
        assert q[19, 0] == pytest.approx(3.715767, abs=5e-4)
        assert q[18, 1] == pytest.approx(3.482259, abs=5e-4)


def test_same_seed_same_records(config):
    a = run_learning(config, episodes=30, seed=7).records
    b = run_learning(config, episodes=30, seed=7).records
    c = run_learning(config, episodes=30, seed=8).records
    drop = [c for c in TIMING_COLUMNS if c in a.steps.columns]
    pd.testing.assert_frame_equal(a.steps.drop(columns=drop), b.steps.drop(columns=drop))
    np.testing.assert_array_equal(a.q, b.q)
    assert not a.steps.drop(columns=drop).equals(c.steps.drop(columns=drop))


def test_execution_follows_the_table_from_random_starts(config):
    env = make_env(config, "hip")
    table = run_learning(config).table
    rec = execute(env, config, table, 300, Rngs.from_seed(0, "hip/execution"))
    starts = rec.episodes["start_state"]
    assert starts.min() == 0 and starts.max() == 17  # 1-based 1..18 (digest §4)
    # every step goes to the stored next state, so from start s it takes 19 - s counted steps
    np.testing.assert_array_equal(rec.episodes["iterations"], 19 - starts)
    assert rec.episodes["reached_goal"].all()
    steps = rec.steps
    np.testing.assert_array_equal(steps["next_state"], np.asarray(table.next_state)[steps["state"]])


def test_execution_start_range_from_config():
    cfg = resolve(None, {"task": {"execution_start": [5, 5]}, "run": {"backend": "grid"}})
    env = make_env(cfg, "knee")
    table = run_learning(cfg, "knee", episodes=10).table
    rec = execute(env, cfg, table, 20, Rngs.from_seed(0))
    assert set(rec.episodes["start_state"]) == {4}


def test_case_iii_reaches_goal_in_eight_moves():
    cfg = resolve(ROOT / "configs" / "case3.yaml", {"run": {"backend": "grid"}})
    rec = run_learning(cfg, episodes=20).records
    # 8 moves from index 1 to 9; the goal move is not counted, so 7 iterations (digest §4)
    assert set(rec.episodes["iterations"]) == {7}
    assert rec.steps.groupby("episode").size().eq(8).all()
