"""What a progress bar shows (rich): the label, the bar, done/total, the rate, the times."""

from __future__ import annotations

from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
)
from rich.text import Text

from biped_cli.cli.eta import clock_text


class RateColumn(ProgressColumn):
    """Items per second (or seconds per item when slower than one a second)."""

    def render(self, task: Task) -> Text:
        speed = task.finished_speed or task.speed
        unit = task.fields.get("unit", "it")
        if not speed:
            return Text(f"-- {unit}/s", style="progress.data.speed")
        shown = f"{speed:.1f} {unit}/s" if speed >= 1 else f"{1 / speed:.1f} s/{unit}"
        return Text(shown, style="progress.data.speed")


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
