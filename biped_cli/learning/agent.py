"""Tabular Q-learning with the thesis's "forgetting mechanism" — plain numbers only.

Faithful (``thesis``, digest §4): epsilon reset to its start value every episode and multiplied
by the decay after every counted step; exploit when r > epsilon or in the last episode; ties go
to the first action (MATLAB ``max``). The thesis calls this epsilon decay its forgetting
mechanism. Two departures for comparison (issue 5), never the default:

* ``standard`` — textbook Q-learning: epsilon set once per run, kept constant, random ties.
* ``value-decay`` — forgetting as Yen & Hickey (2004) describe it: between episodes every
  learned value fades toward zero, ``Q <- value_decay * Q``, so once-rejected actions are
  tried again; exploration as in ``thesis``.
"""

from __future__ import annotations

import numpy as np

from biped_cli.config import AgentConfig

_BLOCK = 4096  # uniforms drawn per refill; one Generator call per block keeps steps cheap


class UniformStream:
    """Uniform [0, 1) draws from one Generator, fetched in blocks (same sequence as one by one)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self._buf: list[float] = []
        self._i = 0

    def next(self) -> float:
        """The next uniform draw."""
        if self._i >= len(self._buf):
            self._buf = self._rng.random(_BLOCK).tolist()
            self._i = 0
        u = self._buf[self._i]
        self._i += 1
        return u


class QAgent:
    """The thesis's agent: a Q table (states x actions) that persists across the episodes of a
    run, epsilon reset every episode and decayed every counted step, ties to the first action."""

    def __init__(self, n_states: int, n_actions: int, cfg: AgentConfig, rng: np.random.Generator):
        self.cfg = cfg
        self.n_actions = n_actions
        self.q: list[list[float]] = [[0.0] * n_actions for _ in range(n_states)]
        self.epsilon = cfg.epsilon
        self._u = UniformStream(rng)
        self._span = cfg.random_high - cfg.random_low

    # -- episode boundaries ---------------------------------------------------------------
    def begin_episode(self) -> None:
        """Reset epsilon to its start value (the thesis's "forgetting mechanism")."""
        self.epsilon = self.cfg.epsilon

    def end_episode(self) -> None:
        """Nothing fades between episodes in the thesis's agent."""

    # -- one step -------------------------------------------------------------------------
    def draw(self) -> float:
        """The step's random number r ~ U(random_low, random_high) (9.1.1 Case II bounds)."""
        return self.cfg.random_low + self._span * self._u.next()

    def select(self, state: int, r: float, last_episode: bool) -> tuple[int, bool]:
        """(action index, explored?) for random number ``r``: exploit when r > epsilon."""
        if r > self.epsilon or (last_episode and self.cfg.exploit_last_episode):
            return self.greedy(state), False
        return min(int(self._u.next() * self.n_actions), self.n_actions - 1), True

    def greedy(self, state: int) -> int:
        """The best action of ``state``; ties go to the first (MATLAB ``max``)."""
        row = self.q[state]
        return row.index(max(row))

    def update(self, state: int, action: int, reward: float, next_state: int | None) -> None:
        """Q(s,a) += alpha * (reward + gamma * max Q(s',:) - Q(s,a)); ``next_state`` None is
        the end of an episode (a terminal move, as the approach's stop): nothing ahead."""
        row = self.q[state]
        ahead = 0.0 if next_state is None else max(self.q[next_state])
        row[action] += self.cfg.alpha * (reward + self.cfg.gamma * ahead - row[action])

    def decay(self) -> None:
        """epsilon <- epsilon * decay after a counted step."""
        self.epsilon *= self.cfg.epsilon_decay

    @property
    def exhausted(self) -> bool:
        """The thesis ends an episode once epsilon < epsilon_min."""
        return self.epsilon < self.cfg.epsilon_min

    def table(self) -> np.ndarray:
        """A copy of the Q table as an array."""
        return np.array(self.q, dtype=float)

    def load(self, q: np.ndarray) -> None:
        """Replace the Q table (execution phase reads it from the lookup store)."""
        self.q = [list(map(float, row)) for row in np.asarray(q)]


class StandardAgent(QAgent):
    """Textbook Q-learning (a labelled departure): epsilon set once per run and kept constant,
    ties broken at random."""

    def begin_episode(self) -> None:
        """Epsilon stays what it is."""

    def decay(self) -> None:
        """Epsilon is constant."""

    def greedy(self, state: int) -> int:
        """The best action of ``state``, a random one among ties."""
        row = self.q[state]
        best = max(row)
        ties = [a for a, v in enumerate(row) if v == best]
        if len(ties) > 1:
            return ties[min(int(self._u.next() * len(ties)), len(ties) - 1)]
        return ties[0]


class ValueDecayAgent(QAgent):
    """Forgetting as Yen & Hickey (2004) describe it (a labelled departure): between episodes
    every learned value fades toward zero, ``Q <- value_decay * Q``; exploration as the thesis."""

    def end_episode(self) -> None:
        """Let every learned value fade toward zero."""
        k = self.cfg.value_decay
        self.q = [[k * v for v in row] for row in self.q]


#: The agent variants by their ``agent.variant`` name; a new variant is a class added here
#: (and its name to ``config.schema.AGENT_VARIANTS``, which a test keeps equal).
AGENTS: dict[str, type[QAgent]] = {
    "thesis": QAgent,
    "standard": StandardAgent,
    "value-decay": ValueDecayAgent,
}


def make_agent(n_states: int, n_actions: int, cfg: AgentConfig,
               rng: np.random.Generator) -> QAgent:
    """The agent of ``cfg.variant``."""
    return AGENTS[cfg.variant](n_states, n_actions, cfg, rng)
