"""The thesis transition rules of the grid environment, one rule per test."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from biped_cli.envs import GridJointEnv, grid_deg, make_env


def env(stay_limit=3, actions=(0, 1), states=21):
    return GridJointEnv(grid_deg(-45, 45, states), actions, stay_limit, 0.99)


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_check_env_every_joint(config, joint):
    check_env(make_env(config, joint), skip_render_check=True)


@pytest.mark.parametrize(
    ("joint", "lo", "hi"), [("hip", -45, 45), ("knee", 0, 90), ("ankle", -30, 30)]
)
def test_grid_is_thesis_linspace(config, joint, lo, hi):
    e = make_env(config, joint)
    assert e.n_states == 21
    np.testing.assert_allclose(e.grid_deg, np.linspace(lo, hi, 21))
    assert e.grid_deg[1] - e.grid_deg[0] == pytest.approx((hi - lo) / 20)


def test_advance_moves_one_index():
    e = env()
    e.reset(options={"start": 4})
    s, _, done, trunc, info = e.step(1)
    assert (s, done, trunc, info["forced"]) == (5, False, False, False)


def test_third_stay_forces_an_advance():
    e = env()
    e.reset(options={"start": 0})
    assert e.step(0)[0] == 0
    assert e.step(0)[0] == 0
    s, _, _, _, info = e.step(0)
    assert s == 1 and info["forced"]


def test_stay_counter_not_reset_by_an_ordinary_advance():
    e = env()
    e.reset(options={"start": 0})
    e.step(0)
    e.step(0)  # counter 2
    e.step(1)  # ordinary advance: counter stays at 2
    s, _, _, _, info = e.step(0)  # counter reaches 3: forced on
    assert s == 2 and info["forced"]


def test_stay_counter_reset_at_episode_start():
    e = env()
    e.reset(options={"start": 0})
    e.step(0)
    e.step(0)
    e.reset(options={"start": 0})
    assert e.step(0)[0] == 0


def test_no_stay_limit_stays_forever():
    e = env(stay_limit=None)
    e.reset(options={"start": 2})
    assert all(e.step(0)[0] == 2 for _ in range(10))


def test_reward_from_state_before_the_move():
    e = env()
    e.reset(options={"start": 17})
    _, reward, *_ = e.step(1)  # 17 -> 18; distance before the move is 20 - 17 = 3
    assert reward == pytest.approx(math.exp(-0.99 * 3))
    # thesis Table 9.3 (9 states, distance 8): exp(-0.99*8) = 0.000363
    e9 = env(states=9)
    e9.reset(options={"start": 0})
    assert e9.step(1)[1] == pytest.approx(0.000363, abs=5e-7)


def test_goal_transition_terminates():
    e = env()
    e.reset(options={"start": 19})
    assert e.step(1)[0:3:2] == (20, True)


def test_forced_advance_into_goal_terminates():
    e = env()
    e.reset(options={"start": 19})
    e.step(0)
    e.step(0)
    s, _, done, _, _ = e.step(0)
    assert (s, done) == (20, True)


def test_step_to_follows_a_stored_state():
    e = env()
    e.reset(options={"start": 3})
    s, reward, done, _, _ = e.step_to(4)
    assert (s, done) == (4, False)
    assert reward == pytest.approx(math.exp(-0.99 * 17))


def test_start_outside_the_grid_is_refused():
    e = env()
    with pytest.raises(ValueError):
        e.reset(options={"start": 20})
