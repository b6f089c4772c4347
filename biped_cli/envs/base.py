"""The joint environment's contract: the thesis's transition rules over one joint's grid.

Digest §4 (App. D `QLearn_episodic_*.m`): an action adds 0 or 1 to the grid index; a "stay"
increments a counter that forces one step forward when it reaches the stay limit; the reward is
computed from the index *before* the move; reaching the goal index terminates the episode.
Backends (the exact grid replica, PyBullet physics) implement only how the joint gets to a
target index and where it really ends up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from biped_cli.envs.picture import grid_picture


@dataclass(frozen=True)
class Move:
    """Where a drive toward a target grid index ended, and what a physics backend measured
    on the way (``extras``: named values, reported in ``info["measure"]``)."""

    reached: int
    stable: bool = True
    extras: dict = field(default_factory=dict)


class JointEnv(gym.Env):
    """One joint walking its grid from ``start_deg`` to ``goal_deg`` (thesis 8.4, App. D).

    Observation: the 0-based grid index. Action: an index into ``actions`` (the thesis's
    action values {0, 1} are index steps). ``info`` carries ``forced`` (the stay rule pushed the
    joint on), ``stable`` and, from a physics backend, ``measure`` (commanded and measured
    angle, ZMP, support margin, torque, simulated time: ``learning.columns.PHYSICS_COLUMNS``).
    ``render_mode="rgb_array"``: ``render()`` returns an RGB picture of the state (``_picture``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}
    render_mode: str | None = None

    def __init__(
        self,
        grid_deg: np.ndarray,
        actions: tuple[int, ...],
        stay_limit: int | None,
        reward_rate: float,
    ) -> None:
        super().__init__()
        self.grid_deg = np.asarray(grid_deg, dtype=float)
        self.n_states = len(self.grid_deg)
        self.actions = tuple(int(a) for a in actions)
        self.stay_limit = stay_limit
        self.reward_rate = float(reward_rate)
        self.observation_space = spaces.Discrete(self.n_states)
        self.action_space = spaces.Discrete(len(self.actions))
        self._state = 0
        self._stays = 0
        self.set_goal(self.n_states - 1)

    def set_goal(self, goal: int) -> None:
        """Move the goal to grid index ``goal`` (dynamic scenario; the thesis's is the last)."""
        if not 1 <= goal < self.n_states:
            raise ValueError(f"goal index {goal} must lie in 1..{self.n_states - 1}")
        self.goal = int(goal)
        # the reward depends only on the index before the move: precompute exp(-rate * distance)
        self._rewards = [
            math.exp(-self.reward_rate * (self.goal - s)) for s in range(self.n_states)
        ]

    # -- backend hooks -------------------------------------------------------------------
    def _on_reset(self, start: int) -> None:
        """Put the joint at ``grid_deg[start]`` (deterministically)."""
        raise NotImplementedError

    def _drive(self, state: int, target: int) -> Move:
        """Drive the joint from grid index ``state`` toward ``target``; report where it got."""
        raise NotImplementedError

    def _picture(self) -> np.ndarray:
        """The state as an RGB image (H, W, 3); a simulator backend shows its robot instead."""
        return grid_picture(self.grid_deg, self._state, self.goal)

    # -- Gymnasium API -------------------------------------------------------------------
    def render(self):
        """The RGB picture of the current state for ``render_mode="rgb_array"``, else None."""
        return self._picture() if self.render_mode == "rgb_array" else None

    @property
    def state(self) -> int:
        """Current 0-based grid index."""
        return self._state

    def reward(self, state: int) -> float:
        """Thesis reward exp(-rate * (goal - state)), from the index before the move."""
        return self._rewards[state]

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at ``options["start"]`` (default index 0) with the stay counter at 0."""
        super().reset(seed=seed)
        start = int((options or {}).get("start", 0))
        if not 0 <= start < self.goal:
            raise ValueError(f"start index {start} must lie in 0..{self.goal - 1}")
        self._stays = 0
        self._on_reset(start)
        self._state = start
        return start, {}

    def step(self, action):
        """Apply the thesis transition rule for ``action`` (an index into ``actions``)."""
        s = self._state
        target = s + self.actions[int(action)]
        if target > self.goal:
            target = self.goal
        forced = False
        if target == s and self.stay_limit is not None:
            self._stays += 1
            if self._stays >= self.stay_limit:
                target = s + 1
                self._stays = 0
                forced = True
        return self._move(s, target, forced)

    def step_to(self, target: int):
        """Drive straight to a stored next state (execution phase, thesis 9.3.3)."""
        s = self._state
        return self._move(s, min(int(target), self.goal), False)

    def _move(self, s: int, target: int, forced: bool):
        move = self._drive(s, target)  # a stay is a drive too: physics may still move the joint
        reached = move.reached if move.stable else s
        self._state = reached
        info = {"forced": forced, "stable": move.stable}
        if move.extras:
            info["measure"] = move.extras
        return reached, self._rewards[s], reached == self.goal, False, info
