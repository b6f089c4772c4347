"""The plan of `biped reproduce`: the thesis's experiment grid and the forgetting study as tasks.

The grid (thesis 9.3.2, 9.3.3): joints hip, knee, ankle x strides 25, 50, 75, 100, 150, 200 x
learning then execution, for K seeds. The forgetting study: learning runs of the three
agent variants in a static and two dynamic scenarios (see ``biped_cli.experiments.forgetting``).

Layout: every run of seed N goes to ``RESULTS/seed-NN/<run name>``. A task is a sequence of
runs that must happen in order (a joint's learning runs before its execution runs); each task
owns its lookup store file, so parallel workers never write the same SQLite file. A rerun skips
runs whose ``run.json`` says complete; the run writer is atomic, so an interrupted run has no
folder and is simply run again. ``parallel`` runs the tasks (loky here, or ``cluster`` on Ray).
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from biped_cli.config import Config, validate
from biped_cli.config.limits import check_sweep_size
from biped_cli.errors import BipedError
from biped_cli.experiments.forgetting import StudyDesign, study_config
from biped_cli.experiments.runfolder import read_run, run_name

log = logging.getLogger(__name__)

STRIDES = (25, 50, 75, 100, 150, 200)
WORKBOOK_CHOICES = ("all", "first", "none")
WALK_POSITIONS = 20  # the walk study's ball positions (experiments.walkstudy.GAPS_M)
# all: thesis + forgetting (walks are slow); approach: the learned approach against the rule
STUDIES = ("all", "thesis", "forgetting", "walk", "approach")


class SweepError(BipedError):
    """A sweep cannot start (bad option, missing optional engine, unreachable cluster)."""


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: its config, what to run, and where its folder and store go."""

    config: Config
    joint: str
    phase: str
    strides: int
    results: Path
    store: Path
    workbooks: bool

    @property
    def folder(self) -> Path:
        """The run folder this spec writes (named as ``biped learn`` names it)."""
        return self.results / run_name(self.config, self.joint, self.phase, self.strides)

    @property
    def outputs(self) -> tuple[Path, ...]:
        """Every folder the run writes (its run folder)."""
        return (self.folder,)

    def complete(self) -> bool:
        """True when the folder's run.json says the run finished."""
        info = read_run(self.folder)
        return bool(info) and info.get("status") == "complete"


# A task's specs are RunSpecs, or a walk study's ``walkstudy.WalkSpec``s (phase "walk"), which
# answer the same: config, phase, results, store, folder, outputs, complete().
Task = tuple[RunSpec, ...]


@dataclass(frozen=True)
class SweepOptions:
    """What `biped reproduce` was asked for."""

    results: Path = Path("results")
    seeds: int = 1
    forgetting_seeds: int = 30
    study: str = "all"
    jobs: int | None = None
    engine: str = "loky"
    address: str | None = None  # a Ray cluster's HOST:PORT (default: RAY_ADDRESS, else local)
    workbooks: str = "first"
    joints: tuple[str, ...] | None = None  # default: every joint of the config
    strides: tuple[int, ...] = STRIDES
    walk_positions: int | None = None  # the walk study's N nearest positions (None: all 20)
    approach_episodes: int | None = None  # the approach study's learning episodes (None: 60)
    command: str = ""


def seed_dir(results: Path, seed: int) -> Path:
    """Where the runs of one seed go: ``RESULTS/seed-NN``."""
    return Path(results) / f"seed-{seed:02d}"


def _with_seed(config: Config, seed: int) -> Config:
    return validate(dataclasses.replace(config, run=dataclasses.replace(config.run, seed=seed)))


def seeds_of(config: Config, n: int) -> range:
    """K consecutive seeds starting at the config's ``run.seed``."""
    return range(config.run.seed, config.run.seed + n)


def thesis_tasks(config: Config, opts: SweepOptions) -> list[Task]:
    """One task per (seed, joint): learning at each stride count, then execution at each."""
    tasks = []
    for i, seed in enumerate(seeds_of(config, opts.seeds)):
        cfg = _with_seed(config, seed)
        where = seed_dir(opts.results, seed)
        books = opts.workbooks == "all" or (opts.workbooks == "first" and i == 0)
        for joint in opts.joints or tuple(config.joints):
            store = where / f"lookup-{joint}.sqlite"
            specs = [
                RunSpec(cfg, joint, phase, n, where, store, books)
                for phase in ("learning", "execution")
                for n in opts.strides
            ]
            tasks.append(tuple(specs))
    return tasks


def forgetting_tasks(config: Config, opts: SweepOptions, design: StudyDesign) -> list[Task]:
    """One task per (seed, variant, scenario): a single learning run."""
    tasks = []
    for seed in seeds_of(config, opts.forgetting_seeds):
        where = seed_dir(opts.results, seed)
        for variant in design.variants:
            for scenario in design.scenarios:
                cfg = _with_seed(study_config(config, design, variant, scenario), seed)
                store = where / f"lookup-{design.joint}-{variant}-{scenario}.sqlite"
                books = opts.workbooks == "all"
                spec = RunSpec(cfg, design.joint, "learning", design.episodes, where, store, books)
                tasks.append((spec,))
    return tasks


def _check_size(config: Config, opts: SweepOptions, design: StudyDesign) -> None:
    """Refuse, before planning anything, a sweep of more tasks than the limit."""
    n = 0
    if opts.study in ("all", "thesis"):
        n += opts.seeds * len(opts.joints or config.joints)
    if opts.study in ("all", "forgetting"):
        n += opts.forgetting_seeds * len(design.variants) * len(design.scenarios)
    if opts.study in ("walk", "approach"):
        n += opts.seeds * min(opts.walk_positions or WALK_POSITIONS, WALK_POSITIONS)
    check_sweep_size(n, f"--study {opts.study} with --seeds {opts.seeds}" + (
        f" and --forgetting-seeds {opts.forgetting_seeds}" if opts.study == "all" else ""))


def plan(config: Config, opts: SweepOptions, design: StudyDesign | None = None) -> list[Task]:
    """All tasks of a sweep; a run both studies share (same folder) is planned once."""
    if opts.study not in STUDIES:
        raise SweepError(f"unknown study {opts.study!r}; choose one of {', '.join(STUDIES)}")
    if opts.workbooks not in WORKBOOK_CHOICES:
        raise SweepError(
            f"--workbooks must be one of {', '.join(WORKBOOK_CHOICES)}, got {opts.workbooks!r}"
        )
    _check_size(config, opts, design or StudyDesign())
    tasks: list[Task] = []
    if opts.study in ("all", "thesis"):
        tasks += thesis_tasks(config, opts)
    if opts.study in ("all", "forgetting"):
        tasks += forgetting_tasks(config, opts, design or StudyDesign())
    if opts.study == "walk":
        from biped_cli.experiments.walkstudy import walk_tasks  # the walk's stack only when asked

        seeded = [(_with_seed(config, s), seed_dir(opts.results, s))
                  for s in seeds_of(config, opts.seeds)]
        tasks += walk_tasks(seeded, opts.walk_positions)
    if opts.study == "approach":
        from biped_cli.experiments.approachstudy import approach_tasks

        seeded = [(_with_seed(config, s), seed_dir(opts.results, s))
                  for s in seeds_of(config, opts.seeds)]
        tasks += approach_tasks(seeded, opts.walk_positions, opts.approach_episodes)
    seen: set[Path] = set()
    unique = []
    for task in tasks:
        kept = tuple(s for s in task if s.folder not in seen)
        seen.update(s.folder for s in kept)
        if kept:
            unique.append(kept)
    return unique


def _store_has(spec: RunSpec) -> bool:
    from biped_cli.experiments.single import store_key
    from biped_cli.learning.store import LookupStore

    found = LookupStore(spec.store).find(store_key(spec.config, spec.joint), spec.strides,
                                        spec.config.run.seed)
    if found is not None and not found[0]["seed_matches"]:
        return False
    return found is not None


def _run_one(spec, command: str) -> None:
    if spec.phase == "walk":  # a walk study's WalkSpec
        spec.run(command)
        return
    from biped_cli.experiments.dispatch import run
    from biped_cli.experiments.request import RunRequest

    req = RunRequest(
        joint=spec.joint,
        phase=spec.phase,
        strides=spec.strides,
        results=spec.results,
        store=spec.store,
        command=command,
        workbooks=spec.workbooks,
        table_strides=spec.strides,
    )
    run(spec.config, req)


def to_run(task: Task) -> tuple[bool, ...]:
    """Which runs of a task still need running, in the task's order.

    A learning run counts as done only if its table is also in the task's store, so an
    execution run after a resume always finds the table it needs.
    """
    todo = []
    for spec in task:
        done = spec.complete()
        if done and spec.phase == "learning" and not _store_has(spec):
            done = False
        todo.append(not done)
    return tuple(todo)


def run_task(task: Task, command: str, todo: Sequence[bool] | None = None) -> int:
    """Run a task's incomplete runs (or those ``todo`` marks) in order; how many it ran."""
    todo = to_run(task) if todo is None else todo
    for spec, run in zip(task, todo):
        if run:
            _run_one(spec, command)
    return sum(todo)


def pending(tasks: Sequence[Task]) -> tuple[list[Task], int]:
    """Tasks with at least one incomplete run, and the number of runs already complete."""
    todo, skipped = [], 0
    for task in tasks:
        complete = [s.complete() for s in task]
        skipped += sum(complete)
        if not all(complete):
            todo.append(task)
    return todo, skipped
