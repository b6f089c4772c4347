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
from biped_cli.config import Config
from biped_cli.envs import make_env
from biped_cli.errors import BipedError, StoreError
from biped_cli.plots import write_plots
from biped_cli.records import RunRecords
from biped_cli.runfolder import ensure_writable, now, run_name, write_metadata
from biped_cli.runner import Progress, Rngs, execute, learn
from biped_cli.store import Key, LookupStore
from biped_cli.workbooks import write_all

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


@dataclass(frozen=True)
class RunOutcome:
    """Where a run went and its headline figures."""

    folder: Path
    records: RunRecords
    timings_s: dict


def check_request(config: Config, req: RunRequest) -> None:
    """Refuse an unknown joint or phase and a stride count below 1 with one line."""
    if req.joint not in config.joints:
        raise BipedError(f"unknown joint {req.joint!r}; choose one of {', '.join(config.joints)}")
    if req.phase not in PHASES:
        raise BipedError(f"unknown phase {req.phase!r}; choose learning or execution")
    if req.strides < 1:
        raise BipedError(f"strides must be a positive whole number, got {req.strides}")


def store_key(config: Config, joint: str) -> Key:
    """The lookup-store key of ``joint`` under ``config``."""
    return Key(config.run.scenario, joint, config.run.leg, config.fingerprint(joint))


def learn_command(config: Config, req: RunRequest, config_path: str | None = None) -> str:
    """The ``biped learn`` command that stores the table ``req`` would execute."""
    parts = ["biped learn", f"--joint {req.joint}", f"--strides {req.table_strides or req.strides}"]
    if config_path:
        parts.append(f"--config {config_path}")
    if config.run.backend != "grid":
        parts.append(f"--backend {config.run.backend}")
    if config.run.scenario != "default":
        parts.append(f"--scenario {config.run.scenario}")
    if Path(req.results) != Path("results"):
        parts.append(f"--results {req.results}")
    if Path(req.store) != Path(req.results) / "lookup.sqlite":
        parts.append(f"--store {req.store}")
    return " ".join(parts)


def run(
    config: Config,
    req: RunRequest,
    progress: Progress | None = None,
    config_path: str | None = None,
) -> RunOutcome:
    """Run one phase for one joint and write its folder; the learning phase stores its table."""
    check_request(config, req)
    store = LookupStore(req.store)
    key = store_key(config, req.joint)
    found = None
    if req.phase == "execution":
        found = store.find(key, req.table_strides)
        if found is None:
            raise StoreError(
                f"no stored {req.joint} table for scenario {config.run.scenario!r} and this "
                f"configuration in {req.store}; run `{learn_command(config, req, config_path)}` first"
            )
    results = ensure_writable(req.results)
    started = now()
    timings: dict[str, float] = {}
    env = make_env(config, req.joint)
    rngs = Rngs.from_seed(config.run.seed, f"{config.run.leg}/{req.joint}/{req.phase}")
    t0 = time.perf_counter()
    try:
        if found is None:
            result = learn(env, config, req.strides, rngs, progress)
            records, table = result.records, result.table
        else:
            meta, table = found
            records = execute(env, config, table, req.strides, rngs, progress)
    finally:
        env.close()
    timings["run_s"] = time.perf_counter() - t0
    folder = results / run_name(config, req.joint, req.phase, req.strides)
    with atomic_dir(folder) as tmp:
        t0 = time.perf_counter()
        records.save(tmp)
        timings["records_s"] = time.perf_counter() - t0
        if req.workbooks:
            t0 = time.perf_counter()
            write_all(records, tmp, req.joint, req.phase, req.strides, config.task.actions)
            timings["workbooks_s"] = time.perf_counter() - t0
            t0 = time.perf_counter()
            write_plots(records, tmp, f"{req.joint.upper()} {req.phase}, {req.strides} strides")
            timings["plots_s"] = time.perf_counter() - t0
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
        write_metadata(tmp, config, req.command, info)
        if req.phase == "learning":
            store.save(key, req.strides, table, config.run.seed, str(folder))
    return RunOutcome(folder, records, timings)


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
