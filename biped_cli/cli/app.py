"""The Typer application every command registers on, and what the commands share."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Annotated

import typer

from biped_cli import __version__
from biped_cli.config import resolve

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


@app.callback(invoke_without_command=True)
def _root(version: Annotated[bool, typer.Option("--version", help="Print the version.")] = False):
    if version:
        typer.echo(f"biped {__version__}")
        raise typer.Exit()


def _command_line() -> str:
    return shlex.join(["biped", *sys.argv[1:]])
