"""The learned lookup table a run leaves behind: Q values, optimal actions, next stable states."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LookupTable:
    """Per grid state: Q row, optimal action index, and the next stable state execution follows.

    ``next_state[s]`` is the last state the learned policy was seen to reach from ``s`` with a
    stable move (thesis 9.3.3: execution follows "the optimal action and the next state values in
    the lookup table"); ``-1`` where learning never left ``s`` (execution then steps by the
    optimal action instead).
    """

    q: np.ndarray
    optimal_action: tuple[int, ...]
    next_state: tuple[int, ...]
    angles_deg: tuple[float, ...]

    @property
    def n_states(self) -> int:
        """Number of grid states."""
        return len(self.optimal_action)


def greedy_actions(q: np.ndarray) -> tuple[int, ...]:
    """Argmax per row with ties to the first action (MATLAB ``max``)."""
    return tuple(int(i) for i in np.argmax(np.asarray(q), axis=1))


def from_learning(q: np.ndarray, successors: dict[int, int], angles_deg) -> LookupTable:
    """The table a learning run stores: its final Q and the successors it observed."""
    n = len(angles_deg)
    return LookupTable(
        q=np.asarray(q, dtype=float).copy(),
        optimal_action=greedy_actions(q),
        next_state=tuple(int(successors.get(s, -1)) for s in range(n)),
        angles_deg=tuple(float(a) for a in angles_deg),
    )
