"""Run folders: collision-free names and the metadata that lets anyone rerun a run."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

from biped_cli.atomic import clean_folder, write_text
from biped_cli.config import Config, dump_yaml
from biped_cli.errors import OutputError
from biped_cli.learning.records import DamagedRunError, read_capped

PACKAGES = (
    "biped",
    "numpy",
    "gymnasium",
    "pandas",
    "openpyxl",
    "matplotlib",
    "pybullet",
    "opencv-python-headless",
    "typer",
    "joblib",
)
RUN_JSON, CONFIG_YAML, COMMAND_TXT = "run.json", "config.yaml", "command.txt"
MAX_RUN_JSON_BYTES = 1_000_000


def run_name(config: Config, joint: str, phase: str, strides: int) -> str:
    """``<joint>-<phase>-<N>-s<seed>-<hash>``: differs whenever what shapes the run does."""
    joints = list(config.joints) if joint == "all" else [joint]
    ident = json.dumps(
        [[config.fingerprint(j) for j in joints], config.run.scenario, config.run.leg]
    )
    digest = hashlib.sha256(ident.encode()).hexdigest()[:8]
    return f"{joint}-{phase}-{strides}-s{config.run.seed}-{digest}"


def ensure_writable(results: Path, option: str = "--results DIR") -> Path:
    """Create ``results`` if needed, clear dead writers' leftovers in it; a one-line
    OutputError, naming the ``option`` that sets it, if it cannot be written."""
    results = Path(results)
    try:
        results.mkdir(parents=True, exist_ok=True)
        probe = results / f".biped-write-probe-{os.getpid()}"  # one per process: parallel runs
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise OutputError(
            f"cannot write results directory {results}: {reason}; pass {option}"
        ) from None
    clean_folder(results)  # what killed runs left here goes before anything new is written
    return results


def versions() -> dict[str, str]:
    """Python and package versions in this environment."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return out


def git_commit() -> dict[str, object] | None:
    """The commit of the biped source tree (and whether it has local changes), if in git."""
    src = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(
            ["git", "-C", str(src), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(src), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": head, "dirty": bool(dirty)}


def now() -> str:
    """UTC time stamp in ISO 8601."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def write_metadata(folder: Path, config: Config, command: str, info: dict) -> None:
    """config.yaml (resolved), command.txt and run.json of a run."""
    write_text(folder / CONFIG_YAML, dump_yaml(config))
    write_text(folder / COMMAND_TXT, command.rstrip() + "\n")
    record = {"seed": config.run.seed, **info, "versions": versions(), "git": git_commit()}
    write_text(folder / RUN_JSON, json.dumps(record, indent=2, default=str) + "\n")


def load_run(folder: Path) -> dict:
    """A run folder's run.json as a dict; DamagedRunError if it is not one (bounded read)."""
    path = Path(folder) / RUN_JSON
    try:
        info = json.loads(read_capped(path, MAX_RUN_JSON_BYTES).decode("utf-8"))
    except (ValueError, RecursionError):
        raise DamagedRunError(f"{path}: not JSON") from None
    if not isinstance(info, dict):
        raise DamagedRunError(f"{path}: not a JSON object")
    return info


def read_run(folder: Path) -> dict | None:
    """A run folder's run.json, or None when absent, damaged or unreadable."""
    try:
        return load_run(folder)
    except DamagedRunError:
        return None
