"""What a learning or execution run is asked to do, what it returns, and its run.json block.

Single-joint runs and hierarchical (``--joint all``) runs share these, so both check requests
the same way and write the same run.json keys.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from biped_cli.config import Config
from biped_cli.config.limits import check_run_size
from biped_cli.errors import BipedError
from biped_cli.experiments.runfolder import now
from biped_cli.learning.records import RunRecords

PHASES = ("learning", "execution")


@dataclass(frozen=True)
class RunRequest:
    """Everything a run needs besides the config: what, how long, where."""

    joint: str
    phase: str
    strides: int
    results: Path
    store: Path
    command: str = ""
    workbooks: bool = True
    table_strides: int | None = None
    provenance: dict | None = None  # e.g. the detection that named the scenario
    learn_hint: str = ""  # the command that would store a missing table (from the CLI)


@dataclass(frozen=True)
class RunOutcome:
    """Where a run went, its records (the first joint's for ``all``) and its run.json."""

    folder: Path
    records: RunRecords
    timings_s: dict
    info: dict = field(default_factory=dict)


def check_request(config: Config, req: RunRequest, joint: str | None = None) -> None:
    """Refuse an unknown joint or phase and a stride count below 1 with one line."""
    joint = joint or req.joint
    if joint not in config.joints:
        raise BipedError(
            f"unknown joint {joint!r}; choose one of {', '.join(config.joints)} or all"
        )
    if req.phase not in PHASES:
        raise BipedError(f"unknown phase {req.phase!r}; choose learning or execution")
    if req.strides < 1:
        raise BipedError(f"strides must be a positive whole number, got {req.strides}")
    check_run_size(config, joint, req.strides, req.workbooks)


def run_info(config: Config, req: RunRequest, started: str, **specific) -> dict:
    """The run.json block every learning/execution run writes, plus its own keys."""
    info = {
        "status": "complete",
        "seed": config.run.seed,
        "joint": req.joint,
        "phase": req.phase,
        "strides": req.strides,
        "scenario": config.run.scenario,
        "backend": config.run.backend,
        "store": str(req.store),
        **specific,
        "started": started,
        "finished": now(),
    }
    if req.provenance:
        info["provenance"] = req.provenance
    return info
