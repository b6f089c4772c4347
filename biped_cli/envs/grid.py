"""The exact replica of the thesis's MATLAB environment: the joint reaches every target."""

from __future__ import annotations

from biped_cli.config.grid import grid_deg
from biped_cli.envs.base import JointEnv, Move

__all__ = ["GridJointEnv", "grid_deg"]


class GridJointEnv(JointEnv):
    """Thesis grid backend (digest §4): a commanded index is always the reached index."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        # one immutable Move per state, built once: the step loop is the hot path
        self._moves = tuple(Move(i) for i in range(self.n_states))

    def _on_reset(self, start: int) -> None:
        """Nothing to move: the grid state is the index itself."""

    def _drive(self, state: int, target: int) -> Move:
        """The MATLAB code moves the joint exactly to the commanded grid angle."""
        return self._moves[target]
