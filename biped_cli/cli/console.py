"""The console: stdout for results, stderr for messages and rich progress bars."""

from __future__ import annotations

from contextlib import contextmanager

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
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


def columns() -> tuple[ProgressColumn, ...]:
    """What a bar shows: label, bar, done/total, rate, time elapsed and time left."""
    return (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
    )


@contextmanager
def progress_bar(total: int | None, label: str, quiet: bool, unit: str = "it"):
    """A rich progress bar on stderr (episodes of a run, runs of a sweep, steps of a report).

    It starts at the first update and is left out when quiet or when stderr is no terminal
    (no bar, and no stray blank line, in logs and pipes). ``update(done, of, label, unit)``
    may switch the bar to a new stage: a new total, label and unit restart its clock.
    """
    if quiet or not err.is_terminal:
        yield None
        return
    bar = Progress(*columns(), console=err, transient=True)
    task = bar.add_task(label, total=total, unit=unit)

    def update(
        done: int, of: int | None = None, label: str | None = None, unit: str | None = None
    ) -> None:
        if not bar.live.is_started:
            bar.start()
        if label is not None and label != bar.tasks[0].description:
            bar.reset(task, total=of, description=label, unit=unit or "it")
        bar.update(task, completed=done, **({"total": of} if of is not None else {}))

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()
