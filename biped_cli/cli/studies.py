"""The commands over many runs: ``biped reproduce`` and ``biped report``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from biped_cli.cli.app import _command_line, _config, app
from biped_cli.cli.console import err, out, progress_bar
from biped_cli.cli.options import Backend, ConfigFile, Quiet, ReportOut, Results


@app.command(short_help="Run the thesis's experiment grid, then the report.")
def reproduce(
    seeds: Annotated[
        int, typer.Option(min=1, metavar="K", help="Seeds of the thesis grid (run.seed, +1, ...).")
    ] = 1,
    forgetting_seeds: Annotated[
        int, typer.Option(min=1, metavar="K", help="Seeds per cell of the forgetting study.")
    ] = 30,
    study: Annotated[
        str,
        typer.Option(
            metavar="STUDY",
            help="all (thesis + forgetting), thesis (the chapter-9 grid), forgetting (the "
            "agent variants) or walk (chapter 8: biped walk over 20 ball positions x seeds x "
            "tables/gait; not in all: ~2 min per seed on 2 cores) or approach (chapter 8: "
            "biped12's approach learned against the hand rule on 20 held-out positions x "
            "seeds; ~2 min per position and seed).",
        ),
    ] = "all",
    walk_positions: Annotated[
        int | None,
        typer.Option(
            min=1, max=20, metavar="N",
            help="The walk or approach study's first N ball positions [default: all 20].",
            show_default=False,
        ),
    ] = None,
    approach_episodes: Annotated[
        int | None,
        typer.Option(
            min=1, max=10_000, metavar="N",
            help="The approach study's learning episodes per walk [default: 60].",
            show_default=False,
        ),
    ] = None,
    backend: Backend = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    jobs: Annotated[
        int | None,
        typer.Option(
            min=1, metavar="N", help="Parallel workers [default: all cores].", show_default=False
        ),
    ] = None,
    engine: Annotated[
        str,
        typer.Option(
            metavar="ENGINE",
            help="loky (this machine) or ray (a Ray cluster; needs the cluster extra).",
        ),
    ] = "loky",
    address: Annotated[
        str | None,
        typer.Option(
            metavar="HOST:PORT",
            help="The Ray cluster to run on with --engine ray (default: RAY_ADDRESS, else a "
            "local Ray).",
            show_default=False,
        ),
    ] = None,
    workbooks: Annotated[
        str,
        typer.Option(
            metavar="WHICH", help="Write the three workbooks for all seeds, the first, or none."
        ),
    ] = "first",
    report: Annotated[bool, typer.Option(help="Write the report when the runs are done.")] = True,
    report_dir: ReportOut = None,
    quiet: Quiet = False,
) -> None:
    """Run the thesis's grid (3 joints x 6 stride counts x learning, execution) and the report.

    --study walk runs the chapter-8 walks instead (README "The walk"), --study approach the
    learned approach against the hand rule (README "The approach, learned").
    """
    from biped_cli.experiments.sweep import SweepOptions
    from biped_cli.studies.reproduce import reproduce as run_sweep

    cfg = _config(config, backend=backend)
    opts = SweepOptions(
        results=results,
        seeds=seeds,
        forgetting_seeds=forgetting_seeds,
        study=study,
        jobs=jobs,
        engine=engine,
        address=address,
        workbooks=workbooks,
        walk_positions=walk_positions,
        approach_episodes=approach_episodes,
        command=_command_line(),
    )
    where = report_dir or results / "report"

    def failure(f) -> None:  # as it happens: the sweep goes on
        err.print(f"biped: {f.line()}", markup=False, highlight=False, soft_wrap=True)

    with progress_bar(None, "runs", quiet, unit="runs", lines=True) as progress:
        steps = (lambda d, n: progress(d, n, "report", "steps")) if progress else None
        summary = run_sweep(cfg, opts, progress, where if report else None, None, steps,
                            on_failure=failure)
    if not quiet:
        failed = f", {len(summary.failed)} tasks failed" if summary.failed else ""
        out.print(
            f"{summary.total} runs: {summary.ran} ran, {summary.skipped} already complete{failed}"
        )
        if report and not summary.failed:
            out.print(f"wrote {where}")
    if summary.failed:
        if not quiet:
            out.print("rerun the same command to retry the failed tasks")
        raise typer.Exit(1)


@app.command("report", short_help="Figures, tables, thesis comparison from saved runs.")
def report_cmd(
    results: Results = Path("results"),
    report_dir: ReportOut = None,
    config: ConfigFile = None,
    backend: Backend = None,
    quiet: Quiet = False,
) -> None:
    """Write figures, tables and the comparison with the thesis from saved run folders."""
    from biped_cli.report.build import build_report
    from biped_cli.report.data import backend_of_runs

    backend = backend or (None if config else backend_of_runs(results))
    with progress_bar(None, "report", quiet, unit="steps") as progress:
        outcome = build_report(
            results, report_dir, _config(config, backend=backend), progress=progress
        )
    for folder, why in outcome.damaged:  # one line each, even when quiet: data was left out
        why = why.removeprefix(f"{folder}/")  # the file, named inside its folder
        err.print(f"biped: warning: skipped damaged run folder {folder}: {why}",
                  markup=False, highlight=False, soft_wrap=True)
    if quiet:
        return
    if outcome.walks and not outcome.runs:
        out.print(f"{outcome.walks} walks, no chapter-9 runs: the walk section only")
    else:
        out.print(
            f"{outcome.runs} runs, {outcome.seeds} seed(s): {outcome.holds} of "
            f"{outcome.compared} thesis values hold; {outcome.figures} figures"
        )
    out.print(f"wrote {outcome.out}")  # whatever it holds, say where
