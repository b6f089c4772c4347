"""The exact replica of the thesis's MATLAB environment: the joint reaches every target."""

from __future__ import annotations

import numpy as np

from biped_cli.envs.base import JointEnv, Move


class GridJointEnv(JointEnv):
    """Thesis grid backend (digest §4): a commanded index is always the reached index."""

    def _on_reset(self, start: int) -> None:
        """Nothing to move: the grid state is the index itself."""

    def _drive(self, state: int, target: int) -> Move:
        """The MATLAB code moves the joint exactly to the commanded grid angle."""
        return Move(target)


def grid_deg(start_deg: float, goal_deg: float, states: int) -> np.ndarray:
    """The thesis's state grid: ``linspace(start, goal, states)`` in degrees (App. D)."""
    return np.linspace(start_deg, goal_deg, states)
