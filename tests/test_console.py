"""Progress bars: done/total, rate, time elapsed and time left; stages switch label and unit."""

import io

from rich.console import Console
from rich.progress import Progress, TimeElapsedColumn, TimeRemainingColumn

from biped_cli.cli import console
from biped_cli.cli.bars import RateColumn, columns
from biped_cli.cli.console import progress_bar


def test_bar_shows_rate_elapsed_and_remaining():
    kinds = {type(c) for c in columns()}
    assert {RateColumn, TimeElapsedColumn, TimeRemainingColumn} <= kinds


def test_rate_reads_per_second_or_seconds_per_item():
    bar = Progress(*columns(), console=Console(file=io.StringIO()))
    task_id = bar.add_task("runs", total=10, unit="runs")
    task = bar.tasks[0]
    assert RateColumn().render(task).plain == "-- runs/s"
    task.finished_speed = 4.0
    assert RateColumn().render(task).plain == "4.0 runs/s"
    task.finished_speed = 0.25
    assert RateColumn().render(task).plain == "4.0 s/runs"
    assert task_id == task.id


def test_update_switches_stage(monkeypatch):
    term = Console(file=io.StringIO(), force_terminal=True, width=120)
    monkeypatch.setattr(console, "err", term)
    with progress_bar(None, "runs", quiet=False, unit="runs") as update:
        update(3, 10)
        update(1, 20, "report", "steps")
    text = term.file.getvalue()
    assert "report" in text and "steps/s" in text and "left" in text
