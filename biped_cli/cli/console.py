"""The console: stdout for results, stderr for messages and rich progress bars."""

from __future__ import annotations

import time
from contextlib import contextmanager
from datetime import timedelta

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
)
from rich.text import Text

err = Console(stderr=True)
out = Console(soft_wrap=True)


class RateColumn(ProgressColumn):
    """Items per second (or seconds per item when slower than one a second)."""

    def render(self, task: Task) -> Text:
        speed = task.finished_speed or task.speed
        unit = task.fields.get("unit", "it")
        if not speed:
            return Text(f"-- {unit}/s", style="progress.data.speed")
        shown = f"{speed:.1f} {unit}/s" if speed >= 1 else f"{1 / speed:.1f} s/{unit}"
        return Text(shown, style="progress.data.speed")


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


class TimeLeftColumn(ProgressColumn):
    """The stage's time left, from its ``Estimate`` (kept in the task's fields)."""

    def render(self, task: Task) -> Text:
        estimate = task.fields.get("estimate")
        left = None if estimate is None else estimate.left_s(int(task.completed), task.total)
        return Text(clock_text(left), style="progress.remaining")


def columns() -> tuple[ProgressColumn, ...]:
    """What a bar shows: label, bar, done/total, rate, time elapsed and time left."""
    return (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeLeftColumn(),
    )


class ProgressLines:
    """Progress for a log (stderr not a terminal): a plain line once a stage has moved (so a
    command refused before any work prints its one error line only, and a rerun with nothing
    to do prints none), then at most one every ``every_s`` seconds, and when it completes."""

    def __init__(self, label: str, unit: str, every_s: float = 15.0, clock=time.monotonic):
        self.label, self.unit, self.every_s, self.clock = label, unit, every_s, clock
        self.estimate = Estimate(clock)
        self.last_s: float | None = None
        self.total: int | None = None

    def __call__(self, done: int, of: int | None = None, label: str | None = None,
                 unit: str | None = None) -> None:
        if label is not None and label != self.label:
            self.label, self.unit, self.total, self.last_s = label, unit or "it", None, None
            self.estimate.restart()
        self.total = of if of is not None else self.total
        self.estimate.seen(done)
        if done <= (self.estimate.start_done or 0):
            return  # nothing done in this stage yet
        now, finished = self.clock(), self.total is not None and done >= self.total
        if self.last_s is not None and now - self.last_s < self.every_s and not finished:
            return
        self.last_s = now
        of_text = f"/{self.total}" if self.total is not None else ""
        share = f" ({100 * done // self.total} %)" if self.total else ""
        unit = "" if self.unit == self.label else f" {self.unit}"
        err.print(f"biped: {self.label} {done}{of_text}{unit}{share}, "
                  f"{clock_text(self.estimate.elapsed_s())} elapsed, "
                  f"{clock_text(self.estimate.left_s(done, self.total))} left",
                  markup=False, highlight=False, soft_wrap=True)


@contextmanager
def progress_bar(total: int | None, label: str, quiet: bool, unit: str = "it",
                 lines: bool = False):
    """A rich progress bar on stderr (episodes of a run, runs of a sweep, steps of a report).

    It starts at the first update and is left out when quiet. When stderr is no terminal
    there is no bar (and no stray blank line in logs and pipes); with ``lines`` there are
    plain progress lines instead (``ProgressLines``), for commands that run for minutes.
    ``update(done, of, label, unit)`` may switch to a new stage: a new total, label and unit
    restart its clock.
    """
    if quiet or not err.is_terminal:
        yield ProgressLines(label, unit) if lines and not quiet else None
        return
    bar = Progress(*columns(), console=err, transient=True)
    estimate = Estimate()
    task = bar.add_task(label, total=total, unit=unit, estimate=estimate)

    def update(
        done: int, of: int | None = None, label: str | None = None, unit: str | None = None
    ) -> None:
        if not bar.live.is_started:
            bar.start()
        if label is not None and label != bar.tasks[0].description:
            bar.reset(task, total=of, description=label, unit=unit or "it", estimate=estimate)
            estimate.restart()
        estimate.seen(done)
        bar.update(task, completed=done, **({"total": of} if of is not None else {}))

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()
