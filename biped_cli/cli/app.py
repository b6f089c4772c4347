"""The `biped` command line: thin commands that resolve one config and call one function."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Annotated

import typer

from biped_cli import __version__
from biped_cli.cli.console import out, progress_bar
from biped_cli.cli.options import (
    SCENARIO_HELP,
    Backend,
    Ball,
    ConfigFile,
    Joint,
    Quiet,
    ReportOut,
    Results,
    Rotation,
    Seed,
    Store,
    Strides,
    TableStrides,
    opt,
)
from biped_cli.cli.walk import walk as walk_command
from biped_cli.config import dump_yaml, resolve
from biped_cli.errors import BipedError

app = typer.Typer(
    name="biped",
    help="Reproduce the thesis's Q-learning biped (hip, knee, ankle) on a grid replica or "
    "PyBullet physics, and write its workbooks, plots and lookup tables.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts show [brackets] literally: they name config keys
)

def _config(config: Path | None, **run):
    return resolve(config, {"run": run})


def _learn_hint() -> str:
    """This command line as the ``biped learn`` that stores the table it needs."""
    args = sys.argv[1:]
    if not args or args[0] != "execute":
        return ""
    args = ["learn", *args[1:]]
    if "--table-strides" in args:  # learn the table with the strides execution asks for
        k = args.index("--table-strides")
        n = args[k + 1 : k + 2]
        del args[k : k + 2]
        for flag in ("--strides", "-n"):
            if flag in args and n:
                args[args.index(flag) + 1] = n[0]
    return shlex.join(["biped", *args])


def _run_phase(phase: str, joint: str, strides: int, quiet: bool, config: Path | None,
               results: Path, store: Path | None, ball=None, rotation: float = 0.0,
               table_strides: int | None = None, **run) -> None:
    from biped_cli.experiments.request import RunRequest
    from biped_cli.experiments.scenario import describe, run_in_scenario

    cfg = _config(config, **run)
    req = RunRequest(
        joint=joint,
        phase=phase,
        strides=strides,
        results=results,
        store=store or results / "lookup.sqlite",
        command=_command_line(),
        table_strides=table_strides,
        learn_hint=_learn_hint(),
    )
    total = strides * (2 * len(cfg.joints) if joint == "all" else 1)
    with progress_bar(total, f"{joint} {phase}", quiet) as progress:
        seen, outcomes = run_in_scenario(cfg, req, progress, ball, rotation)
    if not quiet:
        for line in describe(seen, outcomes):
            out.print(line)


@app.command()
def learn(
    joint: Joint,
    strides: Strides = 200,
    seed: Seed = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    store: Store = None,
    backend: Backend = None,
    scenario: Annotated[str | None, opt(SCENARIO_HELP, "NAME")] = None,
    ball: Ball = None,
    rotation: Rotation = 0.0,
    quiet: Quiet = False,
) -> None:
    """Learning phase: Q-learning from the first grid state, then store the lookup table."""
    _run_phase(
        "learning",
        joint,
        strides,
        quiet,
        config,
        results,
        store,
        ball,
        rotation,
        seed=seed,
        backend=backend,
        scenario=scenario,
    )


@app.command()
def execute(
    joint: Joint,
    strides: Strides = 200,
    seed: Seed = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    store: Store = None,
    backend: Backend = None,
    scenario: Annotated[
        str | None, opt(SCENARIO_HELP + " A new scenario is learned first.", "NAME")
    ] = None,
    ball: Ball = None,
    rotation: Rotation = 0.0,
    table_strides: TableStrides = None,
    quiet: Quiet = False,
) -> None:
    """Execution phase: follow the stored table from random start states (thesis 9.3.3)."""
    _run_phase(
        "execution",
        joint,
        strides,
        quiet,
        config,
        results,
        store,
        ball,
        rotation,
        table_strides,
        seed=seed,
        backend=backend,
        scenario=scenario,
    )


@app.command()
def detect(
    ball: Ball = None,
    rotation: Rotation = 0.0,
    scene: Annotated[Path | None, opt("Your own scene image instead of a rendered one.",
                                       "PHOTO")] = None,
    reference: Annotated[Path | None, opt("Reference image of the ball [default: the "
                                           "shipped rendered one].", "BALL")] = None,
    detector: Annotated[str | None, opt("orb, sift, or surf where the installed OpenCV has "
                                         "it [config vision.detector].", "NAME")] = None,
    camera_height: Annotated[float | None, opt("Camera height above the ground (m), for "
                                                "metres from a photo.", "M")] = None,
    camera_pitch: Annotated[float | None, opt("Camera pitch below the horizon (deg), for "
                                               "metres from a photo.", "DEG")] = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    quiet: Quiet = False,
) -> None:
    """Find the soccer ball in the torso camera's view (or a photo) by feature matching."""
    from biped_cli.experiments.scenario import detect_ball

    cfg = resolve(config, {"vision": {"detector": detector}})
    camera = {
        k: v for k, v in (("height_m", camera_height), ("pitch_deg", camera_pitch)) if v is not None
    }
    summary, folder = detect_ball(cfg.vision, results, ball, rotation, scene, reference, camera)
    if quiet:
        return
    det, loc = summary["detection"], summary["localization"] or {}
    u, v = det["centre_px"]
    out.print(
        f"ball found by {det['detector']}: {det['n_reference_keypoints']} reference / "
        f"{det['n_scene_keypoints']} scene keypoints, {det['n_matches']} matches, "
        f"{det['n_inliers']} inliers, {summary['time_ms']:.1f} ms"
    )
    out.print(f"centre at pixel ({u:.1f}, {v:.1f})")
    if loc.get("world_xyz_m"):
        x, y, _ = loc["world_xyz_m"]
        out.print(
            f"world position x={x:.3f} y={y:.3f} m ({loc['method']}), "
            f"distance {loc['distance_m']:.3f} m; scenario {summary['scenario']}"
        )
    out.print(f"wrote {folder}")


@app.command()
def gait(
    out_file: Annotated[Path, typer.Option("--out", metavar="FILE", help="PNG to write.")] = Path(
        "results/gait_trajectory.png"
    ),
) -> None:
    """Plot the thesis gait: hip, knee, ankle over one 0.8 s period with their 7 waypoints."""
    from biped_cli.experiments.runfolder import ensure_writable
    from biped_cli.locomotion.gait import THESIS_GAIT
    from biped_cli.outputs.gait_plot import plot_gait

    ensure_writable(out_file.parent)
    out.print(f"wrote {plot_gait(THESIS_GAIT, out_file)}")


app.command("walk")(walk_command)


@app.command("config")
def show_config(config: ConfigFile = None) -> None:
    """Print the resolved configuration as commented YAML (defaults < FILE)."""
    typer.echo(dump_yaml(_config(config)), nl=False)


@app.callback(invoke_without_command=True)
def _root(version: Annotated[bool, typer.Option("--version", help="Print the version.")] = False):
    if version:
        typer.echo(f"biped {__version__}")
        raise typer.Exit()


def _command_line() -> str:
    return shlex.join(["biped", *sys.argv[1:]])


def main(argv: list[str] | None = None) -> int:
    """Entry point: every known failure is one line on stderr and a non-zero exit code."""
    args = list(sys.argv[1:] if argv is None else argv)
    if argv is not None:
        sys.argv = ["biped", *args]
    try:
        code = app(args=args, prog_name="biped", standalone_mode=False)
    except typer.TyperException as exc:  # usage errors: bad option, value, or none at all
        ctx = getattr(exc, "ctx", None)
        if type(exc).__name__ == "NoArgsIsHelpError" and ctx is not None:
            print(ctx.get_help(), file=sys.stderr)
        else:
            where = ctx.command_path if ctx is not None else "biped"
            print(f"biped: error: {exc.format_message()} (see `{where} --help`)", file=sys.stderr)
        code = 2
    except (typer.Abort, KeyboardInterrupt):
        code = 130
    except BipedError as exc:
        print(f"biped: error: {exc}", file=sys.stderr)
        code = exc.exit_code
    except typer.Exit as exc:
        code = exc.exit_code
    if code == 130:  # typer turns Ctrl-C into an exit code of 130
        print("biped: interrupted; no partial outputs were kept", file=sys.stderr)
    if argv is None:
        sys.exit(code or 0)
    return int(code or 0)


@app.command()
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
            help="all, thesis (the chapter-9 grid) or forgetting (the agent variants).",
        ),
    ] = "all",
    backend: Backend = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    jobs: Annotated[
        int | None,
        typer.Option(
            min=1, metavar="N", help="Parallel workers (default: all cores).", show_default=False
        ),
    ] = None,
    engine: Annotated[
        str,
        typer.Option(
            metavar="ENGINE",
            help="loky (this machine) or ray (a Ray cluster; needs the cluster extra).",
        ),
    ] = "loky",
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
    """Run the thesis's grid (3 joints x 6 stride counts x learning, execution) and the report."""
    from biped_cli.experiments.sweep import SweepOptions
    from biped_cli.experiments.sweep import reproduce as run_sweep

    cfg = _config(config, backend=backend)
    opts = SweepOptions(
        results=results,
        seeds=seeds,
        forgetting_seeds=forgetting_seeds,
        study=study,
        jobs=jobs,
        engine=engine,
        workbooks=workbooks,
        command=_command_line(),
    )
    where = report_dir or results / "report"
    with progress_bar(None, "runs", quiet) as progress:
        summary = run_sweep(cfg, opts, progress, where if report else None)
    if not quiet:
        out.print(f"{summary.total} runs: {summary.ran} ran, {summary.skipped} already complete")
        if report:
            out.print(f"wrote {where}")


@app.command("report")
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
    outcome = build_report(results, report_dir, _config(config, backend=backend))
    if not quiet:
        out.print(
            f"{outcome.runs} runs, {outcome.seeds} seed(s): {outcome.holds} of "
            f"{outcome.compared} thesis values hold; {outcome.figures} figures"
        )
        out.print(f"wrote {outcome.out}")
