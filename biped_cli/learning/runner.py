"""The learning and execution loops, exactly as the thesis code runs them (digest §4, 9.3.3).

The loops only fill in-memory records; workbooks, plots and the store are written afterwards
from those records (no file I/O in the step loop).
"""

from __future__ import annotations

import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from biped_cli.config import Config, final_goal, goal_at
from biped_cli.config.limits import episode_step_cap
from biped_cli.learning.agent import QAgent, make_agent
from biped_cli.learning.lookup import LookupTable, from_learning
from biped_cli.learning.records import RunRecords, StepLog

if TYPE_CHECKING:  # the walk imports this module: Gymnasium comes with an env, not with it
    from biped_cli.envs import JointEnv

Progress = Callable[[int], None]


@dataclass(frozen=True)
class Rngs:
    """One Generator per consumer, all spawned from the run's single seed."""

    env: np.random.Generator
    agent: np.random.Generator
    starts: np.random.Generator

    @classmethod
    def from_seed(cls, seed: int, stream: str = "") -> Rngs:
        """SeedSequence([seed, crc32(stream)]).spawn(3): env, agent, start states.

        ``stream`` names the run ("hip/learning"), so joints and phases of one seed draw
        independent numbers while the seed alone still determines all of them.
        """
        root = np.random.SeedSequence([seed, zlib.crc32(stream.encode())])
        env, agent, starts = (np.random.default_rng(s) for s in root.spawn(3))
        return cls(env, agent, starts)


@dataclass(frozen=True)
class LearnResult:
    """What a learning run produced: its records and the lookup table to store."""

    records: RunRecords
    table: LookupTable


def _agent(env: JointEnv, config: Config, rng: np.random.Generator) -> QAgent:
    return make_agent(env.n_states, len(env.actions), config.agent, rng)


def learn(
    env: JointEnv,
    config: Config,
    episodes: int,
    rngs: Rngs,
    progress: Progress | None = None,
    clock: Callable[[], float] = time.perf_counter,
) -> LearnResult:
    """Run ``episodes`` learning episodes from grid index 0; the Q table persists across them."""
    agent = _agent(env, config, rngs.agent)
    cap = episode_step_cap(config, env.n_states)  # always finite (config.limits)
    log = StepLog(env.grid_deg, env.actions)
    successors: dict[int, int] = {}
    env.reset(seed=int(rngs.env.integers(2**31)))
    for ep in range(1, episodes + 1):
        last = ep == episodes
        goal = goal_at(config.task, ep, env.n_states) - 1
        if goal != env.goal:  # task.goal; the dynamic scenario: old knowledge becomes outdated
            env.set_goal(goal)
        s, _ = env.reset(options={"start": 0})
        agent.begin_episode()
        elapsed, counted = 0.0, 0
        while True:
            t0 = clock()
            r = agent.draw()
            a, explored = agent.select(s, r, last)
            s2, reward, done, _, info = env.step(a)
            head = (ep, r, a, explored, info["forced"], s, s2, reward)
            if done:  # the goal transition: no update, not counted (App. D)
                log.add(head, False, agent.epsilon, 0.0, env.goal, info)
                successors[s] = s2
                break
            agent.update(s, a, reward, s2)
            agent.decay()
            dt = clock() - t0
            elapsed += dt
            log.add(head, True, agent.epsilon, dt, env.goal, info)
            if s2 != s and info["stable"]:
                successors[s] = s2
            s = s2
            counted += 1
            if agent.exhausted or counted >= cap:
                break
        log.q_tables.append(agent.table())
        agent.end_episode()
        if progress:
            progress(ep)
    return LearnResult(log.to_records(), from_learning(agent.table(), successors, env.grid_deg))


def execute(
    env: JointEnv,
    config: Config,
    table: LookupTable,
    episodes: int,
    rngs: Rngs,
    progress: Progress | None = None,
    clock: Callable[[], float] = time.perf_counter,
) -> RunRecords:
    """Run ``episodes`` execution episodes following the stored table (thesis 9.3.3).

    Each episode starts at a uniformly random index of ``task.execution_start`` (1-based,
    inclusive); each step takes the stored optimal action and moves to the stored next stable
    state, until the goal. The random number and epsilon are still drawn and decayed, as the
    thesis code does, so the workbooks keep their columns; they choose nothing.
    """
    if table.n_states != env.n_states:
        raise ValueError(f"stored table has {table.n_states} states, the grid {env.n_states}")
    agent = _agent(env, config, rngs.agent)
    agent.load(table.q)
    lo, hi = config.task.execution_start
    cap = episode_step_cap(config, env.n_states)  # a move that keeps failing must end too
    log = StepLog(env.grid_deg, env.actions)
    env.set_goal(final_goal(config.task, env.n_states) - 1)
    env.reset(seed=int(rngs.env.integers(2**31)))
    for ep in range(1, episodes + 1):
        start = int(rngs.starts.integers(lo, hi + 1)) - 1
        s, _ = env.reset(options={"start": start})
        agent.begin_episode()
        counted = 0
        while True:
            t0 = clock()
            r = agent.draw()
            a = table.optimal_action[s]
            nxt = table.next_state[s]
            s2, reward, done, _, info = env.step(a) if nxt < 0 else env.step_to(nxt)
            head = (ep, r, a, False, info["forced"], s, s2, reward)
            if done:
                log.add(head, False, agent.epsilon, 0.0, env.goal, info)
                break
            agent.decay()
            dt = clock() - t0
            log.add(head, True, agent.epsilon, dt, env.goal, info)
            s = s2
            counted += 1
            if agent.exhausted or counted >= cap:
                break
        log.q_tables.append(agent.table())
        if progress:
            progress(ep)
    return log.to_records()
