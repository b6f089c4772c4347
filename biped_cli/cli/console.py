"""The console: stdout for results, stderr for messages and rich progress bars (``bars``).

rich is imported at the first message or bar, not with the commands.
"""

from __future__ import annotations

import time
from contextlib import contextmanager

from biped_cli.cli.eta import Estimate, clock_text


class _Console:
    """A rich Console made at its first use: ``biped --help`` never imports rich."""

    def __init__(self, **options) -> None:
        self._options = options
        self._console = None

    def rich(self):
        """The rich Console itself."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._options)
        return self._console

    def __getattr__(self, name: str):
        return getattr(self.rich(), name)


err = _Console(stderr=True)
out = _Console(soft_wrap=True)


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
    from rich.progress import Progress

    from biped_cli.cli.bars import columns

    term = err.rich() if isinstance(err, _Console) else err  # a test may put its own Console
    bar = Progress(*columns(), console=term, transient=True)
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
