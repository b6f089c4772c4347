"""The commands of single runs: ``learn``, ``execute``, ``detect``, ``gait``, ``config``."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Annotated

import typer

from biped_cli.cli.app import _command_line, _config, app
from biped_cli.cli.console import err, out, progress_bar
from biped_cli.cli.options import (
    SCENARIO_HELP,
    Backend,
    Ball,
    ConfigFile,
    Joint,
    Quiet,
    Results,
    Rotation,
    Seed,
    Store,
    Strides,
    TableStrides,
    finite,
    from_config,
    opt,
)
from biped_cli.config import dump_yaml, resolve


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
    with progress_bar(total, f"{joint} {phase}", quiet, unit="episodes") as progress:
        seen, outcomes = run_in_scenario(cfg, req, progress, ball, rotation)
    if not quiet:
        for line in describe(seen, outcomes):
            out.print(line)


@app.command(short_help="Learning phase: Q-learn a joint, store its table.")
def learn(
    joint: Annotated[str | None, typer.Option(
        "--joint", "-j", metavar="JOINT", show_default=False,
        help="Joint: hip, knee or ankle (any joint named in the config), or all (hip, knee, "
        "ankle of one leg, then the other) [required] with --task joint.")] = None,
    task: Annotated[str, opt(
        "joint (a joint's table, the thesis's task; needs --joint) or approach (the approach "
        "to the ball on the free walker biped12: each step's length and the stop, learned on "
        "the physics robot; --ball names the scenario) [default: joint].", "TASK")] = "joint",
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
    """Learning phase: Q-learning from the first grid state, then store the lookup table
    (``--task approach``: the approach to the ball on the free walker, issue 17)."""
    if task != "joint":
        if joint is not None or scenario is not None or backend is not None:
            from biped_cli.errors import ConfigError

            raise ConfigError("--task approach learns on the free walker's physics, for the "
                              "scenario --ball names: drop --joint, --scenario and --backend")
        _learn_approach(task, strides, quiet, config, results, store, ball, seed)
        return
    if joint is None:
        raise typer.BadParameter("--joint is needed (or --task approach)", param_hint="--joint")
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


def _learn_approach(task: str, strides: int, quiet: bool, config: Path | None, results: Path,
                    store: Path | None, ball, seed: int | None) -> None:
    from biped_cli.errors import ConfigError
    from biped_cli.experiments.approachwalk import run_approach_learning
    from biped_cli.experiments.walk import check_ball

    if task != "approach":
        raise ConfigError(f"--task must be joint or approach, got {task!r}")
    if ball is None:
        raise ConfigError("--task approach needs --ball X Y (the scenario)")
    cfg = resolve(config, {"run": {"seed": seed}, "walk": {"robot": "biped12"}})
    xy = check_ball(cfg, ball)
    say = (lambda line: None) if quiet else err.print
    with progress_bar(strides, "approach learning", quiet, unit="episodes") as progress:
        folder, info = run_approach_learning(cfg, xy, strides, results,
                                             store or results / "lookup.sqlite",
                                             _command_line(), say, progress)
    if not quiet:
        ends = ", ".join(f"{n} {k}" for k, n in info["episodes_ended"].items())
        out.print(f"approach learned: {strides} episodes ({ends}) in "
                  f"{info['timings_s']['learning_s']:.1f} s; scenario {info['scenario']}")
        out.print(f"wrote {folder}")


@app.command(short_help="Execution phase: follow a stored table.")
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


@app.command(short_help="Find the ball in the camera's view or a photo.")
def detect(
    ball: Ball = None,
    rotation: Rotation = 0.0,
    scene: Annotated[Path | None, opt("Your own scene image instead of a rendered one "
                                       "[default: render the scene].", "PHOTO")] = None,
    reference: Annotated[Path | None, opt("Reference image of the ball [default: the "
                                           "shipped rendered one].", "BALL")] = None,
    detector: Annotated[str | None, opt("orb, sift, or surf where the installed OpenCV has "
                                         f"it {from_config('vision.detector')}.", "NAME")] = None,
    camera_height: Annotated[float | None, opt(
        "Camera height above the ground (m), for metres from a photo; without it the URDF's "
        f"camera, else {from_config('vision.camera_height_m')}.", "M", callback=finite)] = None,
    camera_pitch: Annotated[float | None, opt(
        "Camera pitch below the horizon (deg), for metres from a photo; without it the URDF's "
        f"camera, else {from_config('vision.camera_pitch_deg')}.", "DEG", callback=finite)] = None,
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
        f"ball found by {det['detector']}: {summary['reference_keypoints']} reference points "
        f"(Fig 9.8), {summary['scene_keypoints']} {summary['scene_keypoints_are']} (Fig 9.9), "
        f"{det['n_matches']} matches, {det['n_inliers']} inliers, {summary['time_ms']:.1f} ms"
    )
    out.print(f"centre at pixel ({u:.1f}, {v:.1f})")
    if loc.get("world_xyz_m"):
        x, y, _ = loc["world_xyz_m"]
        out.print(
            f"world position x={x:.3f} y={y:.3f} m ({loc['method']}), "
            f"distance {loc['distance_m']:.3f} m; scenario {summary['scenario']}"
        )
    out.print(f"wrote {folder}")


@app.command(short_help="Plot the thesis gait over one 0.8 s period.")
def gait(
    out_file: Annotated[Path, typer.Option("--out", metavar="FILE", help="PNG to write.")] = Path(
        "results/gait_trajectory.png"
    ),
) -> None:
    """Plot the thesis gait: hip, knee, ankle over one 0.8 s period with their 7 waypoints."""
    from biped_cli.experiments.runfolder import ensure_writable
    from biped_cli.locomotion.gait import THESIS_GAIT
    from biped_cli.outputs.gait_plot import plot_gait

    ensure_writable(out_file.parent, "another --out FILE")
    out.print(f"wrote {plot_gait(THESIS_GAIT, out_file)}")


@app.command("config", short_help="Print the resolved configuration as YAML.")
def show_config(config: ConfigFile = None) -> None:
    """Print the resolved configuration as commented YAML (defaults < FILE)."""
    typer.echo(dump_yaml(_config(config)), nl=False)
