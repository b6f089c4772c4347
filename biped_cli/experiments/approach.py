"""The approach's learning and execution phases on the physics robot (issue 17).

Learning (the thesis's loop, digest §4, on a task with n actions): the Q table persists
across episodes; each episode resets epsilon (the thesis agent; ``agent.variant`` picks the
others of ``AGENTS``), starts at the hand-over touchdown (``locomotion.approach``), and at
every touchdown draws r, exploits when r > epsilon (ties to the first action: the stop, so an
untried state stops), else explores uniformly among the n actions. Each move is the thesis's
update, ``Q(s,a) += alpha (r + gamma max Q(s',:) - Q(s,a))``: reward 0 and the next
touchdown's state for a step, the true outcome's reward and nothing ahead for the last move.
**Departure** (backward replay, Lin 1992): the moves are updated when the episode has ended,
last move first, not one touchdown later. The reward comes only at the stop, so in move order
an episode carries it back one move; last first, it carries it along the whole approach.
Every move is a counted step, decays epsilon and is one row of the Intermediate workbook (a
stop's next state is its own state: the robot stands there). Each episode draws its own
sensor noise.

Execution: one approach that follows the table's optimal actions (the walk's end).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass

from biped_cli.config import Config
from biped_cli.learning.agent import make_agent
from biped_cli.learning.approach import ApproachTask
from biped_cli.learning.lookup import LookupTable, from_learning
from biped_cli.learning.records import RunRecords, StepLog
from biped_cli.learning.runner import Rngs
from biped_cli.locomotion.approach import ApproachWorld, Episode
from biped_cli.locomotion.protocol import MOVED_M

Progress = Callable[[int], None]


@dataclass(frozen=True)
class ApproachRun:
    """A phase's records (workbooks, plots), its table, and each episode's outcome."""

    records: RunRecords
    table: LookupTable
    episodes: list[Episode]
    seconds: float


def reward_of(episode: Episode, task: ApproachTask, config: Config) -> float:
    """The thesis's reward at a clean stop (true gap); 0 for a fall, a pushed or touched ball,
    a lost ball, a timeout, or a stop outside the walk's band (a miss: its tiny positive
    reward would outbid every untried move of the state)."""
    return stop_reward(episode.ended, episode.result, task, config)


def stop_reward(how: str, r, task: ApproachTask, config: Config) -> float:
    """``reward_of`` from how the approach ended and the walk's result (also the
    Gymnasium environment's reward)."""
    if how != "stopped" or r.ball_touched or r.ball_moved_m > MOVED_M:
        return 0.0
    low, high = config.walk.stop_band_m
    if not low <= r.stop_gap_m <= high:
        return 0.0
    return task.reward(r.stop_gap_m, config.free.stop_aim_m, config.reward_rate)


class _Learner:
    """The chooser of one episode: selects at each touchdown; its moves are updated when the
    episode has ended, last first (``finish``)."""

    def __init__(self, agent, log: StepLog, task: ApproachTask, episode: int, last: bool,
                 explore: bool, clock) -> None:
        self.agent, self.log, self.task = agent, log, task
        self.ep, self.last, self.explore, self.clock = episode, last, explore, clock
        self.prev: tuple | None = None
        self.successors: dict[int, int] = {}
        self.moves: list[tuple] = []  # (state, action, reward, next state) to update

    def __call__(self, state: int, remaining_m: float) -> int:
        if self.prev is not None:
            self._close(0.0, state)
        agent = self.agent
        r = agent.draw()
        if self.explore:
            a, explored = agent.select(state, r, self.last)
        else:
            a, explored = agent.greedy(state), False
        self.prev = (state, a, r, explored, self.clock())
        return a

    def _close(self, reward: float, next_state: int | None) -> None:
        s, a, r, explored, t0 = self.prev
        agent = self.agent
        if self.explore:
            self.moves.append((s, a, reward, next_state))
        agent.decay()
        shown = s if next_state is None else next_state
        if next_state is not None and next_state != s:
            self.successors[s] = next_state
        goal = self.task.state(0.0)
        self.log.add((self.ep, r, a, explored, False, s, shown, reward), True, agent.epsilon,
                     self.clock() - t0, goal, {})
        self.prev = None

    def finish(self, reward: float) -> None:
        """The episode's last move: the outcome's reward, nothing ahead."""
        if self.prev is not None:
            self._close(reward, None)
        for move in reversed(self.moves):
            self.agent.update(*move)
        self.moves.clear()


def run_phase(world: ApproachWorld, config: Config, task: ApproachTask, episodes: int,
              phase: str, table: LookupTable | None = None, progress: Progress | None = None,
              clock: Callable[[], float] = time.perf_counter) -> ApproachRun:
    """``episodes`` approaches from the hand-over: learning (explore and update, each with its
    own sensor noise), or execution (follow ``table``; the walk's own noise, records kept)."""
    t0 = clock()
    learning = phase == "learning"
    rngs = Rngs.from_seed(config.run.seed, f"approach/{phase}")
    how = config.agent if task.alpha is None else dataclasses.replace(config.agent,
                                                                       alpha=task.alpha)
    agent = make_agent(task.n_states, task.n_actions, how, rngs.agent)
    if table is not None:
        agent.load(table.q)
    log = StepLog(task.centres_m(), task.action_values)
    done: list[Episode] = []
    successors: dict[int, int] = {}
    for ep in range(1, episodes + 1):
        agent.begin_episode()
        learner = _Learner(agent, log, task, ep, ep == episodes, learning, clock)
        episode = world.episode(learner, noise=ep if learning else None, keep=not learning)
        learner.finish(reward_of(episode, task, config))
        successors.update(learner.successors)
        log.q_tables.append(agent.table())
        agent.end_episode()
        done.append(episode)
        if progress:
            progress(ep)
    out = table if not learning else from_learning(agent.table(), successors,
                                                   task.centres_m())
    return ApproachRun(log.to_records(), out, done, clock() - t0)
