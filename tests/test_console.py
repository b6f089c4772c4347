"""Progress bars: done/total, rate, time elapsed and time left; stages switch label and unit."""

import io

from rich.console import Console
from rich.progress import Progress, TimeElapsedColumn

from biped_cli.cli import console
from biped_cli.cli.bars import RateColumn, TimeLeftColumn, columns
from biped_cli.cli.console import ProgressLines, progress_bar
from biped_cli.cli.eta import Estimate


class Clock:
    """A hand-moved monotonic clock."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_bar_shows_rate_elapsed_and_remaining():
    kinds = {type(c) for c in columns()}
    assert {RateColumn, TimeElapsedColumn, TimeLeftColumn} <= kinds


def test_time_left_is_the_stage_mean_rate_from_its_first_update():
    clock = Clock()
    est = Estimate(clock)
    est.seen(30)  # 30 of 100 runs were complete before: not speed
    assert est.left_s(30, 100) is None  # nothing done in this stage yet: not known
    clock.now += 60.0  # one 60 s task (rich's 30 s window would have no estimate)
    est.seen(32)
    assert est.left_s(32, 100) == 68 * 30.0  # 2 runs a minute
    est.restart()
    est.seen(0)
    clock.now += 10.0
    assert est.left_s(5, 20) == 30.0
    assert est.left_s(5, None) is None


def test_the_bar_shows_a_real_estimate(monkeypatch):
    term = Console(file=io.StringIO(), force_terminal=True, width=140)
    monkeypatch.setattr(console, "err", term)
    bar = Progress(*columns(), console=term)
    est = Estimate(Clock())
    bar.add_task("runs", total=10, unit="runs", estimate=est)
    task = bar.tasks[0]
    est.seen(0)
    assert TimeLeftColumn().render(task).plain == "-:--:--"
    est.clock.now += 90.0
    task.completed = 3
    assert TimeLeftColumn().render(task).plain == "0:03:30"


def test_redirected_progress_is_plain_lines_at_most_every_15_s(monkeypatch):
    log = Console(file=io.StringIO(), force_terminal=False, width=300)
    monkeypatch.setattr(console, "err", log)
    clock = Clock()
    lines = ProgressLines("runs", "runs", clock=clock)
    lines(0, 40)
    for k in range(1, 40):
        clock.now += 1.0
        lines(k)
    clock.now += 1.0
    lines(40)
    lines(0, 26, "report", "steps")
    clock.now += 2.0
    lines(1)
    text = log.file.getvalue().splitlines()
    assert text[0] == "biped: runs 1/40 (2 %), 0:00:01 elapsed, 0:00:39 left"
    assert text[1] == "biped: runs 16/40 (40 %), 0:00:16 elapsed, 0:00:24 left"
    assert text[3] == "biped: runs 40/40 (100 %), 0:00:40 elapsed, 0:00:00 left"
    assert text[4] == "biped: report 1/26 steps (3 %), 0:00:02 elapsed, 0:00:50 left"
    assert len(text) == 5 and "\x1b" not in log.file.getvalue()


def test_no_progress_line_before_any_work_or_when_all_was_done(monkeypatch):
    log = Console(file=io.StringIO(), force_terminal=False, width=300)
    monkeypatch.setattr(console, "err", log)
    lines = ProgressLines("runs", "runs", clock=Clock())
    lines(0, 40)  # then an error: its line must be the only one
    ProgressLines("runs", "runs", clock=Clock())(36, 36)  # a rerun: all complete already
    assert log.file.getvalue() == ""


def test_progress_lines_only_when_asked_and_never_when_quiet(monkeypatch):
    monkeypatch.setattr(console, "err", Console(file=io.StringIO(), force_terminal=False))
    with progress_bar(None, "runs", quiet=False, lines=True) as update:
        assert isinstance(update, ProgressLines)
    with progress_bar(None, "runs", quiet=True, lines=True) as update:
        assert update is None
    with progress_bar(None, "hip learning", quiet=False) as update:
        assert update is None  # a single run's episodes: no lines in its log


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
