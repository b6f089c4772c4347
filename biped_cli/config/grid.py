"""A joint's learning grid as numbers: ``linspace(start_deg, goal_deg, states)`` (App. D).

Apart from the rest of ``config`` because it needs numpy, which ``biped --help`` never pays
(the package's ``__init__`` does not import this module). The environments build their state
grid with it, and so does the walk when it snaps its waypoints, without importing the
environments (and Gymnasium) for a walk whose tables are stored.
"""

from __future__ import annotations

import numpy as np


def grid_deg(start_deg: float, goal_deg: float, states: int) -> np.ndarray:
    """The thesis's state grid: ``linspace(start, goal, states)`` in degrees (App. D)."""
    return np.linspace(start_deg, goal_deg, states)
