"""The `biped` command line: thin commands that resolve one config and call one function."""

from __future__ import annotations

import shlex
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from biped_cli import __version__
from biped_cli.config import dump_yaml, resolve
from biped_cli.errors import BipedError

app = typer.Typer(
    name="biped",
    help="Reproduce the thesis's Q-learning biped (hip, knee, ankle) on a grid replica or "
    "PyBullet physics, and write its workbooks, plots and lookup tables.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
err = Console(stderr=True)
out = Console()

# -- shared options --------------------------------------------------------------------
Joint = Annotated[
    str,
    typer.Option(
        "--joint",
        "-j",
        help="Joint to train: hip, knee or ankle (any joint named in the config).",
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
    int | None,
    typer.Option(
        min=0, help="Seed of every random draw [config run.seed, default 0].", show_default=False
    ),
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
    Path | None,
    typer.Option(
        metavar="FILE",
        help="Lookup store (SQLite) [default: RESULTS/lookup.sqlite].",
        show_default=False,
    ),
]
Backend = Annotated[
    str | None,
    typer.Option(
        help="grid (exact thesis replica) or pybullet (physics) [config run.backend].",
        show_default=False,
    ),
]
Scenario = Annotated[
    str | None,
    typer.Option(
        help="Scenario key of the lookup store [config run.scenario, default 'default'].",
        show_default=False,
    ),
]
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar or summary.")]


def _config(config: Path | None, **run):
    return resolve(config, {"run": run})


@contextmanager
def _progress(total: int, label: str, quiet: bool):
    """A rich progress bar over episodes on stderr, started at the first finished episode."""
    if quiet:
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

    def update(done: int) -> None:
        if not bar.live.is_started:
            bar.start()
        bar.update(task, completed=done)

    try:
        yield update
    finally:
        if bar.live.is_started:
            bar.stop()


def _run_phase(
    phase: str,
    joint: str,
    strides: int,
    seed,
    config: Path | None,
    results: Path,
    store: Path | None,
    backend,
    scenario,
    quiet: bool,
    table_strides=None,
) -> None:
    from biped_cli.experiment import RunRequest, run

    cfg = _config(config, seed=seed, backend=backend, scenario=scenario)
    req = RunRequest(
        joint=joint,
        phase=phase,
        strides=strides,
        results=results,
        store=store or results / "lookup.sqlite",
        command=_command_line(),
        table_strides=table_strides,
    )
    with _progress(strides, f"{joint} {phase}", quiet) as progress:
        outcome = run(cfg, req, progress, config_path=str(config) if config else None)
    if not quiet:
        h = outcome.records.episodes["iterations"]
        out.print(
            f"{joint} {phase}: {strides} episodes, iterations first {h.iloc[0]}, "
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
    scenario: Scenario = None,
    quiet: Quiet = False,
) -> None:
    """Learning phase: Q-learning from the first grid state, then store the lookup table."""
    _run_phase("learning", joint, strides, seed, config, results, store, backend, scenario, quiet)


@app.command()
def execute(
    joint: Joint,
    strides: Strides = 200,
    seed: Seed = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    store: Store = None,
    backend: Backend = None,
    scenario: Scenario = None,
    table_strides: Annotated[
        int | None,
        typer.Option(
            min=1,
            metavar="N",
            help="Use the table learned with N strides [default: the newest].",
            show_default=False,
        ),
    ] = None,
    quiet: Quiet = False,
) -> None:
    """Execution phase: follow the stored table from random start states (thesis 9.3.3)."""
    _run_phase(
        "execution",
        joint,
        strides,
        seed,
        config,
        results,
        store,
        backend,
        scenario,
        quiet,
        table_strides,
    )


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
