"""Hierarchical training, `--joint all` (thesis 2.8, 4.8.2, 9.3).

The joints of the run's leg learn one after the other, in config order (hip, knee, ankle). Each
later joint learns with the earlier ones held at their learned goal angles. Then the other leg
does the same. Its simulated clock starts half a gait period (0.4 s) after the first leg's.
This delay is bookkeeping: each joint learns in its own simulation, so the right leg's
``sim_time_s`` column is shifted by the delay. The tables are stored per joint and leg. One run
folder holds a sub-folder per leg and joint with that joint's records, workbooks and plots.
"""

from __future__ import annotations

from biped_cli.atomic import atomic_dir
from biped_cli.config import LEGS, Config
from biped_cli.experiments.request import RunOutcome, RunRequest, check_request, run_info
from biped_cli.experiments.runfolder import ensure_writable, now, run_name, write_metadata
from biped_cli.experiments.single import find_table, headline, simulate, store_key, write_outputs
from biped_cli.learning.records import RunRecords
from biped_cli.learning.runner import Progress
from biped_cli.learning.store import LookupStore
from biped_cli.locomotion.gait import THESIS_GAIT

LEG_DELAY_S = THESIS_GAIT.period_s / 2  # the second leg starts half a gait period later


def leg_order(config: Config) -> tuple[str, ...]:
    """The run's leg first, then the other one."""
    first = config.run.leg
    return (first, *[leg for leg in LEGS if leg != first])


def goal_angle_deg(records: RunRecords) -> float:
    """Where the joint ended at the goal of the last episode: measured if physics says so."""
    steps = records.steps
    last = steps[steps["episode"] == steps["episode"].max()].iloc[-1]
    measured = last.get("measured_deg")
    if measured is not None and measured == measured:  # a physics run: the measured angle
        return float(measured)
    return float(last["next_state_deg"])


def _offset(progress: Progress | None, done: int):
    if progress is None:
        return None
    return lambda episodes: progress(done + episodes)


def _train(config: Config, req: RunRequest, tables: dict, progress: Progress | None):
    """Every joint of both legs in order: (records, tables, summaries, timings) by part name."""
    parts, learned, summaries, timings = {}, {}, {}, {}
    done = 0
    for k, leg in enumerate(leg_order(config)):
        fixed: dict[str, float] = {}
        for joint in config.joints:
            found = tables.get((leg, joint))
            records, table, run_s = simulate(
                config, joint, req.phase, req.strides, None if found is None else found[1],
                _offset(progress, done), leg=leg, fixed_deg=dict(fixed),
            )
            done += req.strides
            if k and "sim_time_s" in records.steps.columns:
                records.steps["sim_time_s"] += k * LEG_DELAY_S
            fixed[joint] = goal_angle_deg(records)
            name = f"{leg}-{joint}"
            parts[name], learned[(leg, joint)] = records, table
            summaries[name] = {
                **headline(records),
                "goal_angle_deg": fixed[joint],
                "held_deg": {j: a for j, a in fixed.items() if j != joint},
                "start_delay_s": k * LEG_DELAY_S,
                "table": None if found is None else found[0],
            }
            timings[name] = {"run_s": run_s}
    return parts, learned, summaries, timings


def run_all(config: Config, req: RunRequest, progress: Progress | None = None) -> RunOutcome:
    """Every joint of both legs, hierarchically, into one run folder."""
    for joint in config.joints:  # the per-joint checks, before anything runs
        check_request(config, req, joint)
    store = LookupStore(req.store)
    store.check()  # a bad store is refused before the run, not after it
    tables = {}
    if req.phase == "execution":
        tables = {
            (leg, joint): find_table(config, req, joint, leg)
            for leg in leg_order(config)
            for joint in config.joints
        }
    results = ensure_writable(req.results)
    started = now()
    folder = results / run_name(config, "all", req.phase, req.strides)
    parts, learned, summaries, timings = _train(config, req, tables, progress)
    with atomic_dir(folder) as tmp:
        for name, records in parts.items():
            sub = tmp / name
            sub.mkdir()
            joint = name.split("-", 1)[1]
            timings[name].update(
                write_outputs(sub, records, config, joint, req.phase, req.strides, req.workbooks)
            )
        info = run_info(
            config, req, started,
            legs=list(leg_order(config)),
            joints=list(config.joints),
            fingerprints={j: config.fingerprint(j) for j in config.joints},
            timings_s=timings,
            parts=summaries,
        )
        write_metadata(tmp, config, req.command, info)
    if req.phase == "learning":  # after the folder landed: no table without its run folder
        for (leg, joint), table in learned.items():
            store.save(store_key(config, joint, leg), req.strides, table, config.run.seed,
                       f"{folder}/{leg}-{joint}")
    first = parts[f"{leg_order(config)[0]}-{next(iter(config.joints))}"]
    return RunOutcome(folder, first, {"run_s": sum(t["run_s"] for t in timings.values())}, info)
