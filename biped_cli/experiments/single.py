"""One learning or execution run, from a resolved config to a complete run folder.

learn:   env + agent -> records -> workbooks, plots, CSV, metadata -> lookup store
execute: lookup store -> env + table -> records -> the same outputs

The folder is built under a temporary name and renamed only when every file is written, so
a failed or interrupted run leaves nothing half-written behind.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.config.schema import Config, RunConfig
from biped_cli.envs import make_env
from biped_cli.errors import BipedError, StoreError
from biped_cli.experiments.runfolder import ensure_writable, now, run_name, write_metadata
from biped_cli.learning.records import RunRecords
from biped_cli.learning.runner import Progress, Rngs, execute, learn
from biped_cli.learning.store import Key, LookupStore
from biped_cli.outputs.physics_plot import write_physics_plot
from biped_cli.outputs.plots import write_plots
from biped_cli.outputs.workbooks import write_all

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


@dataclass(frozen=True)
class RunOutcome:
    """Where a run went and its headline figures."""

    folder: Path
    records: RunRecords
    timings_s: dict


def check_request(config: Config, req: RunRequest) -> None:
    """Refuse an unknown joint or phase and a stride count below 1 with one line."""
    if req.joint not in config.joints:
        raise BipedError(
            f"unknown joint {req.joint!r}; choose one of {', '.join(config.joints)} or all"
        )
    if req.phase not in PHASES:
        raise BipedError(f"unknown phase {req.phase!r}; choose learning or execution")
    if req.strides < 1:
        raise BipedError(f"strides must be a positive whole number, got {req.strides}")


def store_key(config: Config, joint: str, leg: str | None = None) -> Key:
    """The lookup-store key of ``joint`` on ``leg`` (default: the run's) under ``config``."""
    return Key(config.run.scenario, joint, leg or config.run.leg, config.fingerprint(joint))


def learn_command(config: Config, req: RunRequest, config_path: str | None = None) -> str:
    """The ``biped learn`` command that stores the table ``req`` would execute."""
    parts = ["biped learn", f"--joint {req.joint}", f"--strides {req.table_strides or req.strides}"]
    if config_path:
        parts.append(f"--config {config_path}")
    if config.run.backend != RunConfig().backend:
        parts.append(f"--backend {config.run.backend}")
    if config.run.scenario != "default":
        parts.append(f"--scenario {config.run.scenario}")
    if Path(req.results) != Path("results"):
        parts.append(f"--results {req.results}")
    if Path(req.store) != Path(req.results) / "lookup.sqlite":
        parts.append(f"--store {req.store}")
    return " ".join(parts)


def find_table(
    config: Config,
    req: RunRequest,
    joint: str,
    leg: str | None = None,
    config_path: str | None = None,
):
    """(metadata, table) an execution run follows; a StoreError naming `biped learn` if none."""
    found = LookupStore(req.store).find(store_key(config, joint, leg), req.table_strides)
    if found is None:
        side = f" ({leg} leg)" if leg and leg != config.run.leg else ""
        raise StoreError(
            f"no stored {joint}{side} table for scenario {config.run.scenario!r} and this "
            f"configuration in {req.store}; run `{learn_command(config, req, config_path)}` first"
        )
    return found


def simulate(
    config: Config,
    joint: str,
    phase: str,
    strides: int,
    table=None,
    progress: Progress | None = None,
    leg: str | None = None,
    fixed_deg: dict[str, float] | None = None,
):
    """Learn (``table`` None) or execute ``table`` for ``joint``: (records, table, seconds)."""
    leg = leg or config.run.leg
    env = make_env(config, joint, fixed_deg=fixed_deg, leg=leg)
    rngs = Rngs.from_seed(config.run.seed, f"{leg}/{joint}/{phase}")
    t0 = time.perf_counter()
    try:
        if table is None:
            result = learn(env, config, strides, rngs, progress)
            records, table = result.records, result.table
        else:
            records = execute(env, config, table, strides, rngs, progress)
    finally:
        env.close()
    return records, table, time.perf_counter() - t0


def write_outputs(
    folder: Path,
    records: RunRecords,
    config: Config,
    joint: str,
    phase: str,
    strides: int,
    workbooks: bool = True,
) -> dict[str, float]:
    """Records, and optionally the three workbooks and plots, into ``folder``; timings."""
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    records.save(folder)
    timings["records_s"] = time.perf_counter() - t0
    if workbooks:
        t0 = time.perf_counter()
        write_all(records, folder, joint, phase, strides, config.task.actions)
        timings["workbooks_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        label = f"{joint.upper()} {phase}, {strides} strides"
        write_plots(records, folder, label)
        write_physics_plot(records, folder, label, config.physics.zmp_margin_m)
        timings["plots_s"] = time.perf_counter() - t0
    return timings


def run(
    config: Config,
    req: RunRequest,
    progress: Progress | None = None,
    config_path: str | None = None,
) -> RunOutcome:
    """Run one phase for one joint and write its folder; the learning phase stores its table."""
    if req.joint == "all":
        from biped_cli.experiments.hierarchy import (
            run_all,  # hip, knee, ankle of both legs (thesis 9.3)
        )

        return run_all(config, req, progress, config_path)
    check_request(config, req)
    store = LookupStore(req.store)
    found = (
        find_table(config, req, req.joint, None, config_path) if req.phase == "execution" else None
    )
    results = ensure_writable(req.results)
    started = now()
    records, table, run_s = simulate(
        config, req.joint, req.phase, req.strides, None if found is None else found[1], progress
    )
    folder = results / run_name(config, req.joint, req.phase, req.strides)
    with atomic_dir(folder) as tmp:
        timings = {
            "run_s": run_s,
            **write_outputs(tmp, records, config, req.joint, req.phase, req.strides, req.workbooks),
        }
        info = {
            "status": "complete",
            "joint": req.joint,
            "phase": req.phase,
            "strides": req.strides,
            "scenario": config.run.scenario,
            "leg": config.run.leg,
            "backend": config.run.backend,
            "fingerprint": config.fingerprint(req.joint),
            "store": str(req.store),
            "table": None if found is None else found[0],
            "started": started,
            "finished": now(),
            "timings_s": timings,
            "summary": headline(records),
        }
        if req.provenance:
            info["provenance"] = req.provenance
        write_metadata(tmp, config, req.command, info)
        if req.phase == "learning":
            store.save(
                store_key(config, req.joint), req.strides, table, config.run.seed, str(folder)
            )
    return RunOutcome(folder, records, timings)


def has_table(config: Config, req: RunRequest) -> bool:
    """Whether the store holds the table an execution run of ``req`` would follow."""
    return LookupStore(req.store).find(store_key(config, req.joint), req.table_strides) is not None


def headline(records: RunRecords) -> dict:
    """Figures the thesis quotes: first-episode and later iterations, min and max."""
    it = records.episodes["iterations"]
    return {
        "episodes": int(len(it)),
        "first_iterations": int(it.iloc[0]) if len(it) else None,
        "mean_iterations_after_10": float(it.iloc[10:].mean()) if len(it) > 10 else None,
        "min_iterations": int(it.min()) if len(it) else None,
        "max_iterations": int(it.max()) if len(it) else None,
        "reached_goal": int(records.episodes["reached_goal"].sum()),
    }
