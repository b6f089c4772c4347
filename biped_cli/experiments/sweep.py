"""`biped reproduce`: the thesis's experiment grid and the forgetting study, run in parallel.

The grid (thesis 9.3.2, 9.3.3): joints hip, knee, ankle x strides 25, 50, 75, 100, 150, 200 x
learning then execution, for K seeds. The forgetting study: learning runs of the three
agent variants in a static and two dynamic scenarios (see ``biped_cli.experiments.forgetting``).

Layout: every run of seed N goes to ``RESULTS/seed-NN/<run name>``. A task is a sequence of
runs that must happen in order (a joint's learning runs before its execution runs); each task
owns its lookup store file, so parallel workers never write the same SQLite file. A rerun skips
runs whose ``run.json`` says complete; the run writer is atomic, so an interrupted run has no
folder and is simply run again.
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from biped_cli.config import Config, validate
from biped_cli.errors import BipedError
from biped_cli.experiments.forgetting import StudyDesign, study_config
from biped_cli.experiments.runfolder import read_run, run_name

log = logging.getLogger(__name__)

STRIDES = (25, 50, 75, 100, 150, 200)
WORKBOOK_CHOICES = ("all", "first", "none")
ENGINES = ("loky", "ray")
STUDIES = ("all", "thesis", "forgetting")


class SweepError(BipedError):
    """A sweep cannot start (bad option, missing optional engine)."""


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

    def complete(self) -> bool:
        """True when the folder's run.json says the run finished."""
        info = read_run(self.folder)
        return bool(info) and info.get("status") == "complete"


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
    workbooks: str = "first"
    joints: tuple[str, ...] | None = None  # default: every joint of the config
    strides: tuple[int, ...] = STRIDES
    command: str = ""


@dataclass(frozen=True)
class SweepSummary:
    """How many runs a sweep had, skipped (already complete) and ran."""

    total: int
    skipped: int
    ran: int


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


def plan(config: Config, opts: SweepOptions, design: StudyDesign | None = None) -> list[Task]:
    """All tasks of a sweep; a run both studies share (same folder) is planned once."""
    if opts.study not in STUDIES:
        raise SweepError(f"unknown study {opts.study!r}; choose one of {', '.join(STUDIES)}")
    if opts.workbooks not in WORKBOOK_CHOICES:
        raise SweepError(
            f"--workbooks must be one of {', '.join(WORKBOOK_CHOICES)}, got {opts.workbooks!r}"
        )
    tasks: list[Task] = []
    if opts.study in ("all", "thesis"):
        tasks += thesis_tasks(config, opts)
    if opts.study in ("all", "forgetting"):
        tasks += forgetting_tasks(config, opts, design or StudyDesign())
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


def _run_one(spec: RunSpec, command: str) -> None:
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


def run_task(task: Task, command: str) -> int:
    """Run a task's incomplete runs in order; returns how many runs it ran.

    A learning run counts as done only if its table is also in the task's store, so an
    execution run after a resume always finds the table it needs.
    """
    ran = 0
    for spec in task:
        done = spec.complete()
        if done and spec.phase == "learning" and not _store_has(spec):
            done = False
        if not done:
            _run_one(spec, command)
            ran += 1
    return ran


def _pending(tasks: Sequence[Task]) -> tuple[list[Task], int]:
    """Tasks with at least one incomplete run, and the number of runs already complete."""
    todo, skipped = [], 0
    for task in tasks:
        complete = [s.complete() for s in task]
        skipped += sum(complete)
        if not all(complete):
            todo.append(task)
    return todo, skipped


def _engine(name: str) -> str:
    """The joblib backend of an ``--engine``: loky here, or Ray's (registered when installed)."""
    if name not in ENGINES:
        raise SweepError(f"--engine must be one of {', '.join(ENGINES)}, got {name!r}")
    if name == "ray":
        try:
            from ray.util.joblib import register_ray
        except ImportError:
            raise SweepError(
                "--engine ray needs Ray; install it with `pip install 'biped[cluster]'`"
            ) from None
        register_ray()
    return name


def _results(tasks: Sequence[Task], jobs: int, engine: str, command: str) -> Iterator[int]:
    """Run tasks through joblib, yielding each task's run count as it finishes."""
    import joblib

    if jobs == 1 and engine == "loky":
        for task in tasks:  # in-process: no worker start-up, plain tracebacks
            yield run_task(task, command)
        return
    calls = [joblib.delayed(run_task)(task, command) for task in tasks]
    with joblib.parallel_config(backend=engine):
        if engine == "loky":
            yield from joblib.Parallel(n_jobs=jobs, return_as="generator_unordered")(calls)
            return
        # Ray's joblib backend returns lists only: run in rounds so the progress bar moves
        step = 4 * jobs
        for i in range(0, len(calls), step):
            yield from joblib.Parallel(n_jobs=jobs)(calls[i : i + step])


def default_jobs() -> int:
    """All the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def execute_plan(
    tasks: Sequence[Task],
    jobs: int | None = None,
    engine: str = "loky",
    command: str = "",
    progress: Callable[[int, int], None] | None = None,
) -> SweepSummary:
    """Run every incomplete run of ``tasks``; ``progress(done, total)`` after each task."""
    eng = _engine(engine)
    jobs = jobs or default_jobs()
    if jobs < 1:
        raise SweepError(f"--jobs must be >= 1, got {jobs}")
    total = sum(len(t) for t in tasks)
    todo, skipped = _pending(tasks)
    log.info("sweep: %d runs, %d already complete, %d tasks to run", total, skipped, len(todo))
    done = skipped
    if progress:
        progress(done, total)
    ran = 0
    for count in _results(todo, jobs, eng, command):
        ran += count
        # a learning run redone because its table was missing was counted as skipped too
        done = min(total, done + count)
        if progress:
            progress(done, total)
    return SweepSummary(total=total, skipped=total - ran, ran=ran)
