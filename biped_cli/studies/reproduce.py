"""``biped reproduce``: the thesis's sweep (and the forgetting study), then the report."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

from biped_cli.config import Config
from biped_cli.experiments.cluster import TaskFailure
from biped_cli.experiments.forgetting import StudyDesign
from biped_cli.experiments.parallel import SweepSummary, execute_plan
from biped_cli.experiments.runfolder import RUN_JSON
from biped_cli.experiments.sweep import SweepOptions, Task, plan
from biped_cli.report.build import REPORT_HTML, build_report


def reproduce(
    config: Config,
    opts: SweepOptions,
    progress: Callable[[int, int], None] | None = None,
    report_out: Path | None = None,
    design: StudyDesign | None = None,
    report_progress: Callable[[int, int], None] | None = None,
    on_failure: Callable[[TaskFailure], None] | None = None,
) -> SweepSummary:
    """Plan and run the sweep, then write the report into ``report_out`` (None: no report).

    ``progress(done, total)`` after each run, ``report_progress`` after each step of the report.
    A rerun that ran nothing keeps a report that is newer than every run of the plan. A sweep
    in which a task failed writes no report (its summary lists the failures; rerun it).
    """
    tasks = plan(config, opts, design)
    summary = execute_plan(
        tasks, opts.jobs, opts.engine, opts.command, progress, opts.address, on_failure
    )
    if summary.failed:
        return summary
    if report_out is not None and not (summary.ran == 0 and _report_is_fresh(tasks, report_out)):
        build_report(opts.results, report_out, config, design, report_progress)
    return summary


def _report_is_fresh(tasks: Sequence[Task], out: Path) -> bool:
    """True when the report in ``out`` is newer than every run of the plan (nothing to redo)."""
    try:
        written = (Path(out) / REPORT_HTML).stat().st_mtime
        newest = max((s.folder / RUN_JSON).stat().st_mtime for t in tasks for s in t)
    except (OSError, ValueError):
        return False
    return written > newest
