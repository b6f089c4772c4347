"""``biped walk --robot biped12`` with a learned approach, and ``biped learn --task approach``
(issue 17): the thesis's learning and execution phases for the approach to the ball.

1. Walk by the normal plan to the hand-over touchdown (``locomotion.approach``); the robot's
   first sighting of the ball names the scenario (``vision.scenario_grid_m``, thesis 9.3.1).
2. Look the scenario's approach table up in the lookup store (the walk's seed, the task's
   fingerprint, the episodes asked): present and sound → reused (execution phase); absent,
   another seed's or damaged → learned from the hand-over (learning phase), then stored.
3. Walk the approach on the table's optimal actions from the same hand-over, and score it.

The run folder appears whole: the walk's own files, and the phase's records, Intermediate,
Final and Graph workbooks and plots in ``approach-learning/`` (when it learned) and
``approach-execution/`` (the walk's approach, one episode). The table is stored once the
folder has landed. A walk that reuses the table learned by the walk whose folder it replaces
(the same settings name the same folder) keeps that walk's ``approach-learning/``.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import time
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.config import Config
from biped_cli.errors import ConfigError, DamagedTableError
from biped_cli.experiments.approach import ApproachRun, run_phase
from biped_cli.experiments.detection import load_reference, scenario_key
from biped_cli.experiments.freewalk import folder_name, free_info, result_info, write_free_files
from biped_cli.experiments.runfolder import ensure_writable, now, write_metadata
from biped_cli.learning.approach import LEG, TASK, ApproachTask, fingerprint
from biped_cli.learning.lookup import LookupTable
from biped_cli.learning.store import Key, LookupStore
from biped_cli.locomotion.approach import ApproachWorld

APPROACHES = ("learned", "rule")  # what `biped walk --approach` takes


def task_fingerprint(config: Config, task: ApproachTask) -> str:
    """Everything that shapes what the approach learns (not the seed, not the scenario)."""
    walk = {k: v for k, v in dataclasses.asdict(config.walk).items()
            if k not in ("gif_fps", "gif_size_px", "tick_decimation", "kick")}
    return fingerprint(task, dataclasses.asdict(config.agent), dataclasses.asdict(config.free),
                       dataclasses.asdict(config.physics), dataclasses.asdict(config.vision),
                       walk, {"reward_rate": config.reward_rate})


def approach_folder(config: Config, xy, episodes: int) -> str:
    """The learned approach's walk folder: the free walk's name with ``approach-e<N>`` after
    the guide (N learning episodes), so a walk of other episodes has a folder of its own."""
    g = config.walk.guide_mode
    return folder_name(config, xy).replace(f"-{g}-", f"-{g}-approach-e{episodes}-", 1)


def stored_table(store: LookupStore, key: Key, task: ApproachTask, episodes: int,
                 seed: int) -> LookupTable | None:
    """This seed's sound table of the task's shape, or None (then it is learned again)."""
    try:
        found = store.find(key, episodes, seed)
    except DamagedTableError:
        return None
    if found is None or found[0]["seed"] != seed:
        return None
    table = found[1]
    if table.q.shape != (task.n_states, task.n_actions):
        return None
    return table


def _story(run: ApproachRun | None, approach: str, scenario: str, episodes: int,
           seconds: float, task: ApproachTask, walk: ApproachRun, rate: float) -> dict:
    ep = walk.episodes[0]
    story = {"approach": approach, "approach_scenario": scenario,
             "approach_episodes": episodes, "approach_learning_s": seconds,
             "approach_bin_m": task.bin_m, "approach_start_m": task.start_m,
             "approach_steps_m": list(task.steps_m), "approach_reward_rate": rate,
             "approach_decisions": [{"remaining_m": round(d.remaining_m, 4),
                                     "state": d.state, "action": task.label(d.action)}
                                    for d in ep.decisions],
             "approach_ended": ep.ended}
    if run is not None:
        story["approach_learning"] = {
            "stopped": sum(e.ended == "stopped" for e in run.episodes),
            "fell": sum(e.ended == "fell" for e in run.episodes),
            "pushed": sum(e.ended == "pushed" for e in run.episodes)}
    return story


def _write_phase(folder: Path, run: ApproachRun, phase: str, episodes: int,
                 task: ApproachTask) -> None:
    from biped_cli.outputs.plots import write_plots
    from biped_cli.outputs.workbooks import write_all

    folder.mkdir(exist_ok=True)
    run.records.save(folder)
    write_all(run.records, folder, TASK, phase, episodes, task.action_values)
    write_plots(run.records, folder, f"approach ({phase})")


def _approach(world: ApproachWorld, config: Config, task: ApproachTask, store: LookupStore,
              say, progress):
    """The walk's approach from the hand-over: (result, the walk's run, the learning run or
    None, run.json's approach keys, the store key)."""
    seen = world.first_sighting()
    if not world.handed_over or seen is None:  # it fell or lost the ball before
        return world.prefix_result(), None, None, {"approach": "none"}, None
    seed = config.run.seed
    scenario = scenario_key(seen, config.vision.scenario_grid_m)
    key = Key(scenario, TASK, LEG, task_fingerprint(config, task))
    t0 = time.perf_counter()
    table = stored_table(store, key, task, task.episodes, seed)
    approach, learned = ("reused" if table is not None else "learned"), None
    if table is None:
        say(f"approach: scenario {scenario} has no stored table for seed {seed}; "
            f"learning it ({task.episodes} episodes on the physics robot)")
        learned = run_phase(world, config, task, task.episodes, "learning", progress=progress)
        table = learned.table
    seconds = time.perf_counter() - t0
    say(f"approach: {approach} the table of scenario {scenario} in {seconds:.1f} s")
    walked = run_phase(world, config, task, 1, "execution", table)
    story = _story(learned, approach, scenario, task.episodes, seconds, task, walked,
                   config.reward_rate)
    return walked.episodes[0].result, walked, learned, story, key


def run_approach_walk(config: Config, req, xy, say, progress=None,
                      task: ApproachTask | None = None) -> tuple[Path, dict]:
    """The free walk with its approach from the store or learned first; (folder, run.json)."""
    if req.push_ns:
        raise ConfigError("--push is walked with the hand rule's approach: add --approach rule")
    episodes = getattr(req, "approach_episodes", None)
    task = task or (ApproachTask(episodes=episodes) if episodes else ApproachTask())
    store = LookupStore(req.store)
    store.check()
    results = ensure_writable(req.results)
    started, timings = now(), {}
    seed = config.run.seed
    folder = results / approach_folder(config, xy, task.episodes)
    info = free_info(config, xy, say)
    with ApproachWorld(config, xy, load_reference(config.vision), task) as world:
        result, walked, learned, story, key = _approach(world, config, task, store, say,
                                                        progress)
    info["phase"] = "none" if walked is None else "learning" if learned else "execution"
    lookup_s = story.get("approach_learning_s", 0.0)  # the walk's wall time leaves it out
    timings["walk_s"], timings["simulated_s"] = result.wall_s - lookup_s, result.sim_s
    timings["approach_s"] = lookup_s
    info.update(result_info(result), **story)
    kept = learned is None and walked is not None and _learned_here(store, key, task, seed, folder)
    if kept:  # the walk that learned the table wrote this folder: its learning stays
        info["approach_learning_kept"] = True
    with atomic_dir(folder) as tmp:
        t0 = time.perf_counter()
        write_free_files(tmp, config, result, xy)
        if learned is not None:
            _write_phase(tmp / "approach-learning", learned, "learning", task.episodes, task)
        elif kept:
            shutil.copytree(folder / "approach-learning", tmp / "approach-learning")
        if walked is not None:
            _write_phase(tmp / "approach-execution", walked, "execution", 1, task)
        timings["outputs_s"] = time.perf_counter() - t0
        write_metadata(tmp, config, req.command, {"started": started, "finished": now(),
                                                   **info, "timings_s": timings})
    if learned is not None:
        store.save(key, task.episodes, learned.table, seed, str(folder))
    return folder, json.loads((folder / "run.json").read_text(encoding="utf-8"))


def _learned_here(store: LookupStore, key: Key, task: ApproachTask, seed: int,
                  folder: Path) -> bool:
    """Whether the reused table was learned by the walk whose folder this walk replaces (same
    settings, same name) and that folder still has its ``approach-learning/``."""
    found = store.find(key, task.episodes, seed)
    return (found is not None and found[0]["seed"] == seed and found[0]["run_dir"] == str(folder)
            and (folder / "approach-learning").is_dir())


def approach_of(config: Config, approach: str | None, push_ns: float | None = None) -> str:
    """The approach a walk takes: on biped12 the learned one unless ``--approach rule`` is
    asked (it reached every held-out ball, the hand rule all but one, README The approach,
    learned) or the walk is pushed (a push is walked by the hand rule); the thesis robot's own
    stop otherwise; a wrong ask is one line."""
    if approach is None:
        return "learned" if config.walk.robot == "biped12" and not push_ns else "rule"
    if approach not in APPROACHES:
        raise ConfigError(f"--approach must be one of {', '.join(APPROACHES)}, got {approach!r}")
    if config.walk.robot != "biped12":
        raise ConfigError("--approach is for the free walker: add --robot biped12")
    return approach


def run_approach_learning(config: Config, xy, episodes: int, results: Path, store_path: Path,
                          command: str, say, progress=None) -> tuple[Path, dict]:
    """``biped learn --task approach``: the learning phase alone, stored; (folder, run.json).
    A walk that never reaches the hand-over (it fell, lost the ball) learns nothing: a
    ConfigError says so."""
    task = ApproachTask(episodes=episodes)
    store = LookupStore(store_path)
    store.check()
    results = ensure_writable(results)
    started, seed = now(), config.run.seed
    say(f"approach learning: walking the normal plan to {task.start_m} m before the aim")
    with ApproachWorld(config, xy, load_reference(config.vision), task) as world:
        seen = world.first_sighting()
        if not world.handed_over or seen is None:
            why = world.prefix_result()
            raise ConfigError(f"the walk to the ball at {xy[0]:.2f} {xy[1]:.2f} m never came "
                              f"within {task.start_m} m of the aim ({why.outcome.value}"
                              f"{'' if why.reason is None else ': ' + why.reason}); nothing "
                              "to learn")
        scenario = scenario_key(seen, config.vision.scenario_grid_m)
        fp = task_fingerprint(config, task)
        run = run_phase(world, config, task, episodes, "learning", progress=progress)
    ends = [e.ended for e in run.episodes]
    info = {"task": TASK, "phase": "learning", "strides": episodes, "scenario": scenario,
            "ball_xy_m": list(xy), "fingerprint": fp, "stop_aim_m": config.free.stop_aim_m,
            "approach_bin_m": task.bin_m, "approach_start_m": task.start_m,
            "approach_steps_m": list(task.steps_m),
            "episodes_ended": {k: ends.count(k) for k in sorted(set(ends))},
            "greedy_actions": [task.label(a) for a in run.table.optimal_action],
            "timings_s": {"learning_s": run.seconds,
                          "hand_over_s": world.prefix_wall_s}}
    folder = results / f"learn-approach-x{xy[0]:.2f}-y{xy[1]:.2f}-s{seed}-{fp[:8]}-{episodes}"
    with atomic_dir(folder) as tmp:
        _write_phase(tmp, run, "learning", episodes, task)
        write_metadata(tmp, config, command, {"started": started, "finished": now(), **info})
    store.save(Key(scenario, TASK, LEG, fp), episodes, run.table, seed, str(folder))
    say(f"approach: learned the table of scenario {scenario} in {run.seconds:.1f} s")
    return folder, json.loads((folder / "run.json").read_text(encoding="utf-8"))
