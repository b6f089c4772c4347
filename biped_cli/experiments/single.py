"""One joint's learning or execution run, from a resolved config to a complete run folder.

learn:   env + agent -> records -> workbooks, plots, CSV, metadata -> lookup store
execute: lookup store -> env + table -> records -> the same outputs

The folder is built under a temporary name and renamed only when every file is written, so
a failed or interrupted run leaves nothing half-written behind.
"""

from __future__ import annotations

import time
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.config import Config
from biped_cli.envs import make_env
from biped_cli.errors import StoreError
from biped_cli.experiments.request import RunOutcome, RunRequest, check_request, run_info
from biped_cli.experiments.runfolder import ensure_writable, now, run_name, write_metadata
from biped_cli.learning.records import RunRecords
from biped_cli.learning.runner import Progress, Rngs, execute, learn
from biped_cli.learning.store import Key, LookupStore


def store_key(config: Config, joint: str, leg: str | None = None) -> Key:
    """The lookup-store key of ``joint`` on ``leg`` (default: the run's) under ``config``."""
    return Key(config.run.scenario, joint, leg or config.run.leg, config.fingerprint(joint))


def find_table(config: Config, req: RunRequest, joint: str, leg: str | None = None):
    """(metadata, table) an execution run follows; a StoreError naming `biped learn` if none."""
    found = LookupStore(req.store).find(store_key(config, joint, leg), req.table_strides,
                                        config.run.seed)
    if found is None:
        side = f" ({leg} leg)" if leg and leg != config.run.leg else ""
        raise StoreError(
            f"no stored {joint}{side} table for scenario {config.run.scenario!r} and this "
            f"configuration in {req.store}; "
            + (f"run `{req.learn_hint}` first" if req.learn_hint else "learn it first")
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
    # xlsxwriter and matplotlib only for a run that writes them (sweeps and studies do not)
    from biped_cli.outputs.physics_plot import write_physics_plot
    from biped_cli.outputs.plots import write_plots
    from biped_cli.outputs.workbooks import write_all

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


def run_single(config: Config, req: RunRequest, progress: Progress | None = None) -> RunOutcome:
    """Run one phase for one joint and write its folder; the learning phase stores its table."""
    check_request(config, req)
    store = LookupStore(req.store)
    store.check()  # a bad store is refused before the run, not after it
    found = find_table(config, req, req.joint) if req.phase == "execution" else None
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
        info = run_info(
            config, req, started,
            leg=config.run.leg,
            fingerprint=config.fingerprint(req.joint),
            table=None if found is None else found[0],
            timings_s=timings,
            summary=headline(records),
        )
        write_metadata(tmp, config, req.command, info)
    if req.phase == "learning":  # after the folder landed: no table without its run folder
        store.save(store_key(config, req.joint), req.strides, table, config.run.seed, str(folder))
    return RunOutcome(folder, records, timings, info)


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
