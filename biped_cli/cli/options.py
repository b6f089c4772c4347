"""The options the commands share: each with its metavar, units, default and config key."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer


def opt(help: str, metavar: str | None = None, *names: str, **kw):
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
    int | None, opt("Seed of every random draw [config run.seed, default 0].", "S", min=0)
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
    Path | None, opt("Lookup store (SQLite) [default: RESULTS/lookup.sqlite].", "FILE")
]
Backend = Annotated[
    str | None,
    opt("grid (exact thesis replica) or pybullet (physics) [config run.backend].", "BACKEND"),
]
SCENARIO_HELP = (
    "Scenario key of the lookup store [config run.scenario, default 'default']. 'auto' detects "
    "the ball with the torso camera and keys the tables by its position."
)
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar or summary.")]


def finite(value):
    """Refuse NaN and infinities in a number option (and in each number of a tuple)."""
    numbers = value if isinstance(value, tuple) else (value,)
    if any(v is not None and not math.isfinite(v) for v in numbers):
        raise typer.BadParameter(f"must be finite numbers, got {value!r}")
    return value


Ball = Annotated[
    tuple[float, float] | None,
    typer.Option(
        callback=finite,
        metavar="X Y",
        help="Ball position on the ground, world metres "
        "[config vision.ball_default_xy, default 1.5 0].",
        show_default=False,
    ),
]
Rotation = Annotated[
    float,
    typer.Option(callback=finite, metavar="DEG", help="In-plane rotation of the ball (deg)."),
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


ReportOut = Annotated[
    Path | None,
    typer.Option(
        "--out", metavar="DIR", help="Report folder (default: RESULTS/report).", show_default=False
    ),
]
