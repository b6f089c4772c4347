"""The `biped` command line: thin commands that resolve one config and call one function."""

from __future__ import annotations

import json
import shlex
import sys
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from biped_cli import __version__
from biped_cli.config.schema import dump_yaml, resolve
from biped_cli.errors import BipedError, ConfigError

app = typer.Typer(
    name="biped",
    help="Reproduce the thesis's Q-learning biped (hip, knee, ankle) on a grid replica or "
    "PyBullet physics, and write its workbooks, plots and lookup tables.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts show [brackets] literally: they name config keys
)
err = Console(stderr=True)
out = Console(soft_wrap=True)

# -- shared options --------------------------------------------------------------------


def _opt(help: str, metavar: str | None = None, *names: str, **kw):
    """A Typer option with no default shown (its default is the config's or none)."""
    return typer.Option(*names, metavar=metavar, help=help, show_default=False, **kw)


Joint = Annotated[
    str,
    typer.Option(
        "--joint",
        "-j",
        metavar="JOINT",
        help="Joint: hip, knee or ankle (any joint named in the config), or all (hip, knee, "
        "ankle of one leg, then the other).",
        show_default=False,
    ),
]
Strides = Annotated[
    int,
    typer.Option(
        "--strides",
        "-n",
        min=1,
        metavar="N",
        help="Episodes ('strides') to run; the thesis uses 25, 50, 75, 100, 150, 200.",
    ),
]
Seed = Annotated[
    int | None, _opt("Seed of every random draw [config run.seed, default 0].", "S", min=0)
]
ConfigFile = Annotated[
    Path | None,
    typer.Option(
        "--config",
        "-c",
        metavar="FILE",
        help="YAML config layered over the embedded thesis defaults (see configs/).",
        show_default=False,
    ),
]
Results = Annotated[Path, typer.Option(metavar="DIR", help="Folder for run folders.")]
Store = Annotated[
    Path | None, _opt("Lookup store (SQLite) [default: RESULTS/lookup.sqlite].", "FILE")
]
Backend = Annotated[
    str | None,
    _opt("grid (exact thesis replica) or pybullet (physics) [config run.backend].", "BACKEND"),
]
SCENARIO_HELP = (
    "Scenario key of the lookup store [config run.scenario, default 'default']. 'auto' detects "
    "the ball with the torso camera and keys the tables by its position."
)
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar or summary.")]


def _config(config: Path | None, **run):
    return resolve(config, {"run": run})


@contextmanager
def _progress(total: int | None, label: str, quiet: bool):
    """A rich progress bar on stderr (episodes of a run, or runs of a sweep).

    It starts at the first update and is left out when quiet or when stderr is no terminal
    (no bar, and no stray blank line, in logs and pipes).
    """
    if quiet or not err.is_terminal:
        yield None
        return
    bar = Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    )
    task = bar.add_task(label, total=total)

    def update(done: int, of: int | None = None) -> None:
        if not bar.live.is_started:
            bar.start()
        bar.update(task, completed=done, **({"total": of} if of is not None else {}))

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()


Ball = Annotated[
    tuple[float, float] | None,
    typer.Option(
        metavar="X Y",
        help="Ball position on the ground, world metres "
        "[config vision.ball_default_xy, default 1.5 0].",
        show_default=False,
    ),
]
Rotation = Annotated[
    float, typer.Option(metavar="DEG", help="In-plane rotation of the ball (deg).")
]
TableStrides = Annotated[
    int | None,
    typer.Option(
        min=1,
        metavar="N",
        help="Use the table learned with N strides [default: the newest].",
        show_default=False,
    ),
]


def _run_phase(
    phase: str,
    joint: str,
    strides: int,
    quiet: bool,
    config: Path | None,
    results: Path,
    store: Path | None,
    ball=None,
    rotation: float = 0.0,
    table_strides: int | None = None,
    **run,
) -> None:
    from biped_cli.experiments.scenario import run_in_scenario
    from biped_cli.experiments.single import RunRequest

    cfg = _config(config, **run)
    req = RunRequest(
        joint=joint,
        phase=phase,
        strides=strides,
        results=results,
        store=store or results / "lookup.sqlite",
        command=_command_line(),
        table_strides=table_strides,
    )
    total = strides * (2 * len(cfg.joints) if joint == "all" else 1)
    with _progress(total, f"{joint} {phase}", quiet) as progress:
        seen, outcomes = run_in_scenario(
            cfg, req, progress, str(config) if config else None, ball, rotation
        )
    if quiet:
        return
    if seen is not None:
        loc = seen.summary["localization"] or {}
        xyz = loc.get("world_xyz_m") or [float("nan")] * 2
        out.print(
            f"ball at x={xyz[0]:.2f} y={xyz[1]:.2f} m -> scenario {seen.scenario}"
            + (" (new: learned from scratch)" if len(outcomes) > 1 else "")
        )
    for outcome in outcomes:
        if joint == "all":
            parts = json.loads((outcome.folder / "run.json").read_text())["parts"]
            for name, p in parts.items():
                out.print(
                    f"{name}: iterations first {p['first_iterations']}, min "
                    f"{p['min_iterations']}, max {p['max_iterations']}; goal at "
                    f"{p['goal_angle_deg']:.1f} deg"
                )
            out.print(f"wrote {outcome.folder}")
            continue
        h = outcome.records.episodes["iterations"]
        info = outcome.folder.name.split("-")[1]
        out.print(
            f"{joint} {info}: {len(h)} episodes, iterations first {h.iloc[0]}, "
            f"min {h.min()}, max {h.max()}; {outcome.timings_s['run_s']:.2f} s"
        )
        out.print(f"wrote {outcome.folder}")


@app.command()
def learn(
    joint: Joint,
    strides: Strides = 200,
    seed: Seed = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    store: Store = None,
    backend: Backend = None,
    scenario: Annotated[str | None, _opt(SCENARIO_HELP, "NAME")] = None,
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
        str | None, _opt(SCENARIO_HELP + " A new scenario is learned first.", "NAME")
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
    scene: Annotated[Path | None, _opt("Your own scene image instead of a rendered one.",
                                       "PHOTO")] = None,
    reference: Annotated[Path | None, _opt("Reference image of the ball [default: the "
                                           "shipped rendered one].", "BALL")] = None,
    detector: Annotated[str | None, _opt("orb, sift, or surf where the installed OpenCV has "
                                         "it [config vision.detector].", "NAME")] = None,
    camera_height: Annotated[float | None, _opt("Camera height above the ground (m), for "
                                                "metres from a photo.", "M")] = None,
    camera_pitch: Annotated[float | None, _opt("Camera pitch below the horizon (deg), for "
                                               "metres from a photo.", "DEG")] = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    quiet: Quiet = False,
) -> None:
    """Find the soccer ball in the torso camera's view (or a photo) by feature matching."""
    from biped_cli.experiments.detection import run_detection
    from biped_cli.experiments.scenario import detection_folder

    cfg = _config(config)
    vision_cfg = cfg.vision if detector is None else replace(cfg.vision, detector=detector)
    problems = vision_cfg.validate()
    if problems:
        raise ConfigError(problems[0])
    camera = {
        k: v for k, v in (("height_m", camera_height), ("pitch_deg", camera_pitch)) if v is not None
    }
    xy = tuple(vision_cfg.ball_default_xy if ball is None else ball)
    # The run folder is created only when there is something to write (not on bad input).
    folder = detection_folder(results, vision_cfg, None if scene else xy, rotation, scene,
                              reference, camera or None)
    summary = run_detection(
        vision_cfg,
        ball_xy=xy,
        rotation_deg=rotation,
        out_dir=folder,
        scene_path=scene,
        reference_path=reference,
        camera_params=camera or None,
    )
    if quiet:
        return
    det, loc = summary["detection"], summary["localization"] or {}
    u, v = det["centre_px"]
    out.print(
        f"ball found by {det['detector']}: {summary['reference_keypoints']} reference points "
        f"(Fig 9.8), {summary['scene_keypoints']} {summary['scene_keypoints_are']} (Fig 9.9), "
        f"{det['n_matches']} matches, "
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


# -- reproduce / report --------------------------------------------------------------
ReportOut = Annotated[
    Path | None,
    typer.Option(
        "--out", metavar="DIR", help="Report folder (default: RESULTS/report).", show_default=False
    ),
]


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
    with _progress(None, "runs", quiet) as progress:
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
