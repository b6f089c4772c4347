"""Shared fixtures: the default config, a temporary results folder, a CLI runner."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from biped_cli.config import resolve

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def config():
    """The embedded thesis configuration (grid backend)."""
    return resolve(None, {"run": {"backend": "grid"}})


@pytest.fixture
def cli(tmp_path, capsys):
    """Run ``biped ARGS`` in-process: returns (exit code, stdout, stderr)."""
    from biped_cli.cli.main import main

    def run(*args: str):
        code = main([str(a) for a in args])
        captured = capsys.readouterr()
        return code, captured.out, captured.err

    return run
