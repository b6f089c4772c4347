"""How long a stage of work has left: its mean rate since it started (no rich here)."""

from __future__ import annotations

import time
from datetime import timedelta


class Estimate:
    """Time left in a stage at its mean rate so far: from the first update of the stage (what
    was already done then, such as a sweep's complete runs, is not counted as speed).

    Rich's own estimate averages the updates of the last 30 s, so a sweep whose tasks take
    longer than that shows no estimate at all.
    """

    def __init__(self, clock=time.monotonic) -> None:
        self.clock = clock
        self.start_done: int | None = None
        self.start_s = 0.0

    def restart(self) -> None:
        """A new stage: the next update starts the clock again."""
        self.start_done = None

    def seen(self, done: int) -> None:
        """Note an update (the first of a stage starts its clock)."""
        if self.start_done is None:
            self.start_done, self.start_s = done, self.clock()

    def elapsed_s(self) -> float:
        return 0.0 if self.start_done is None else self.clock() - self.start_s

    def left_s(self, done: int, total: int | None) -> float | None:
        """Seconds left, or None until one item of this stage is done (or with no total)."""
        if self.start_done is None or total is None or done <= self.start_done:
            return None
        rate = (done - self.start_done) / max(self.elapsed_s(), 1e-9)
        return max(total - done, 0) / rate


def clock_text(seconds: float | None) -> str:
    """H:MM:SS, or -:--:-- when not known."""
    return "-:--:--" if seconds is None else str(timedelta(seconds=round(seconds)))
