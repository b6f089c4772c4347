"""The approach to the ball as a Q-learning task in the thesis's form (issue 17; beyond the
thesis's joint tasks): pure numbers, no physics.

* **States**: the robot's own estimate of the remaining distance from where a stop would leave
  its feet to the stop aim, in bins of ``bin_m``; bin 0 collects everything below ``low_m``
  (walked past the aim), the last bin everything above ``high_m``.
* **Actions**: "stop" (close the feet beside the foot that just landed), then the next
  step's length, longest first. The stop comes first so that an untried state (ties go to the
  first action, as MATLAB's ``max``) stops rather than walks on into the ball: an episode's
  untried tail then ends in a stop whose reward says something, where walking on only
  pushed the ball (a departure from the first version, which walked on).
* **Reward**: the thesis's shape, ``exp(-rate * |gap - aim| / bin_m)``, once, at the stop,
  from the true gap (simulator truth); an approach that falls, pushes the ball, runs out of
  decisions or stops outside the walk's band (a miss) ends with no reward.

The action values (``action_values``) are the step lengths in whole millimetres, 0 for the
stop, so the thesis's workbooks show them in their "Current Action" column.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

TASK = "approach"  # the store's "joint" column and the workbooks' name for this task
LEG = "-"  # the store's leg column: the approach belongs to no leg


@dataclass(frozen=True)
class ApproachTask:
    """The approach task's states, actions and reward."""

    bin_m: float = 0.04  # state resolution (m): a third of the mid step
    # the bins' edges sit half a bin either side of the aim, so one bin is "at the aim"
    low_m: float = -0.14  # below this (past the aim) is bin 0
    high_m: float = 0.50  # above this is the last bin
    # the approach starts at the first touchdown this close to the aim: two or three steps
    # out, so every episode spends its few decisions where they matter (was 0.8 m: most
    # episodes ended far out, and the states at the aim were seldom tried)
    start_m: float = 0.40
    steps_m: tuple[float, ...] = (0.18, 0.14, 0.10, 0.06)
    max_decisions: int = 10  # an approach with more touchdowns than this has timed out
    # the approach's learning rate (None: agent.alpha, 0.99): 0.5, the thesis text's other
    # value (digest §4), so that one noisy episode (a fall at a stop, a stop a bin off) does
    # not overwrite what the others taught: at 0.99 a Q value is its last sample
    alpha: float | None = 0.5
    episodes: int = 60  # learning episodes (the thesis's strides) unless asked otherwise

    @property
    def n_states(self) -> int:
        """Bins from ``low_m`` to ``high_m``, plus one below and one above."""
        return int(round((self.high_m - self.low_m) / self.bin_m)) + 2

    @property
    def n_actions(self) -> int:
        """The step lengths and the stop."""
        return len(self.steps_m) + 1

    @property
    def stop(self) -> int:
        """The stop's action index (the first)."""
        return 0

    def step_m(self, action: int) -> float:
        """The step length (m) of a step action; 0 for the stop."""
        return 0.0 if action == self.stop else self.steps_m[action - 1]

    def step_action(self, i: int) -> int:
        """The action index of ``steps_m[i]``."""
        return i + 1

    @property
    def action_values(self) -> tuple[int, ...]:
        """Each action as the workbooks show it: 0 for the stop, step lengths in mm."""
        return (0,) + tuple(int(round(1000 * s)) for s in self.steps_m)

    def label(self, action: int) -> str:
        """A person's name for an action."""
        return "stop" if action == self.stop else f"step {self.step_m(action):.2f} m"

    def state(self, remaining_m: float) -> int:
        """The bin of an estimated remaining distance (m)."""
        if not math.isfinite(remaining_m) or remaining_m < self.low_m:
            return 0
        k = 1 + int(math.floor((remaining_m - self.low_m) / self.bin_m))
        return min(k, self.n_states - 1)

    def centres_m(self) -> np.ndarray:
        """Each state's remaining distance (m): bin centres; the two open ends at their edge
        less (more) half a bin."""
        inner = self.low_m + self.bin_m * (np.arange(self.n_states - 2) + 0.5)
        return np.concatenate([[self.low_m - self.bin_m / 2], inner,
                               [self.high_m + self.bin_m / 2]])

    def reward(self, gap_m: float, aim_m: float, rate: float) -> float:
        """The thesis's reward shape at the stop, from the true gap (m)."""
        return float(math.exp(-rate * abs(gap_m - aim_m) / self.bin_m))

    def validate(self) -> list[str]:
        """Problems with these settings (empty when fine)."""
        bad = []
        if not 0.005 <= self.bin_m <= 0.2:
            bad.append(f"approach bin must be 0.005-0.2 m, got {self.bin_m}")
        if not self.low_m < 0 < self.start_m <= self.high_m:
            bad.append("approach bins need low < 0 < start <= high")
        if not self.steps_m or any(not 0.0 < s <= 0.35 for s in self.steps_m):
            bad.append("approach step lengths must be in (0, 0.35] m")
        if self.alpha is not None and not 0.0 < self.alpha <= 1.0:
            bad.append(f"approach alpha must be in (0, 1], got {self.alpha}")
        if self.episodes < 1 or self.max_decisions < 1:
            bad.append("approach episodes and decisions must be >= 1")
        return bad


def fingerprint(task: ApproachTask, *parts: dict) -> str:
    """A hash of the task and of every configuration part that shapes what it learns."""
    blob = json.dumps([dataclasses.asdict(task), *parts], sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def rule_action(task: ApproachTask, remaining_m: float) -> int:
    """What the hand rule amounts to at a touchdown, in the task's actions: stop within half a
    bin of the aim or past it; else the longest step that does not pass the aim (the last
    step is then the planner's shorter closing step, the nearest length here)."""
    if remaining_m <= task.bin_m / 2:
        return task.stop
    fits = [i for i, s in enumerate(task.steps_m) if s <= remaining_m + task.bin_m / 2]
    if fits:
        return task.step_action(fits[0])
    return task.step_action(min(range(len(task.steps_m)),
                                key=lambda i: abs(task.steps_m[i] - remaining_m)))
