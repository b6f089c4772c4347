"""The Q-learning agent against values computed by hand (digest §4)."""

import math

import numpy as np
import pytest

from biped_cli.config import AgentConfig
from biped_cli.learning.agent import make_agent


def agent(**kw):
    return make_agent(21, 2, AgentConfig(**kw), np.random.default_rng(0))


def test_one_q_update_by_hand():
    a = agent()
    a.q[19][1] = 0.0
    a.q[20] = [3.715767, 0.0]
    # reward of state 19 (distance 2): exp(-0.99*2) = 0.138069...
    r = math.exp(-0.99 * 2)
    a.update(19, 1, r, 20)
    # 0 + 0.99 * (0.138069 + 0.9*3.715767 - 0) = 0.99 * 3.482259 = 3.447437
    assert a.q[19][1] == pytest.approx(0.99 * (0.1380692 + 0.9 * 3.715767), abs=1e-6)
    assert a.q[19][1] == pytest.approx(3.447437, abs=1e-6)


def test_update_uses_existing_value():
    a = agent()
    a.q[5] = [1.0, 2.0]
    a.q[6] = [0.5, 4.0]
    a.update(5, 0, 0.25, 6)
    # 1 + 0.99*(0.25 + 0.9*4 - 1) = 1 + 0.99*2.85 = 3.8215
    assert a.q[5][0] == pytest.approx(3.8215)


def test_ties_go_to_the_first_action():
    a = agent()
    assert a.greedy(0) == 0
    a.q[3] = [2.0, 2.0]
    assert a.greedy(3) == 0
    a.q[3] = [1.0, 2.0]
    assert a.greedy(3) == 1


def test_exploit_when_r_above_epsilon_and_in_last_episode():
    a = agent()
    a.q[0] = [0.0, 1.0]
    assert a.select(0, 0.51, last_episode=False) == (1, False)
    assert a.select(0, 0.10, last_episode=True) == (1, False)
    _, explored = a.select(0, 0.49, last_episode=False)
    assert explored


def test_epsilon_reset_each_episode_and_decayed_per_step():
    a = agent()
    a.decay()
    a.decay()
    assert a.epsilon == pytest.approx(0.5 * 0.98**2)
    a.begin_episode()
    assert a.epsilon == 0.5


def test_random_number_bounds_case_ii():
    a = agent(random_low=0.4, random_high=0.6)
    draws = [a.draw() for _ in range(2000)]
    assert 0.4 <= min(draws) and max(draws) < 0.6


def test_standard_variant_keeps_epsilon_and_breaks_ties_randomly():
    a = agent(variant="standard")
    a.decay()
    a.begin_episode()
    assert a.epsilon == 0.5
    picks = {a.greedy(0) for _ in range(50)}
    assert picks == {0, 1}


def test_value_decay_fades_values_between_episodes():
    a = agent(variant="value-decay", value_decay=0.5)
    a.q[2] = [2.0, 4.0]
    a.end_episode()
    assert a.q[2] == [1.0, 2.0]


def test_exhausted_below_epsilon_min():
    a = agent(epsilon=1e-5 * 1.01)
    assert not a.exhausted
    a.decay()
    assert a.exhausted


def test_every_configured_variant_has_one_agent_class():
    from biped_cli.config import AGENT_VARIANTS
    from biped_cli.learning.agent import AGENTS, make_agent

    assert tuple(AGENTS) == AGENT_VARIANTS
    for name, cls in AGENTS.items():
        agent = make_agent(21, 2, AgentConfig(variant=name), np.random.default_rng(0))
        assert type(agent) is cls
