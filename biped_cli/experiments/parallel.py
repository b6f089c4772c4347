"""A sweep's tasks run in parallel: the engine (loky on this machine, or Ray), progress, summary.

loky workers share this machine's disk and write their run folders and stores directly. Ray
tasks may run on other machines, so ``cluster`` ships their folders back and the driver writes
them. Either way a rerun runs only what is incomplete, and a task that failed is simply rerun.
"""

from __future__ import annotations

import logging
import os
import re
import shutil
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from biped_cli.experiments.cluster import TaskFailure, TaskOutcome, ray_outcomes
from biped_cli.experiments.sweep import SweepError, Task, pending, run_task

log = logging.getLogger(__name__)

ENGINES = ("loky", "ray")


@dataclass(frozen=True)
class SweepSummary:
    """How many runs a sweep had, skipped (already complete) and ran; the tasks that failed."""

    total: int
    skipped: int
    ran: int
    failed: tuple[TaskFailure, ...] = ()


def default_jobs() -> int:
    """All the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


_WATCHED: set[int] = set()  # drivers this worker process already watches


def _driver_alive(pid: int) -> bool:
    """True while ``pid`` runs: neither gone nor a zombie (killed, not yet reaped)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            return f.read().rsplit(b")", 1)[1].split()[0] != b"Z"
    except (OSError, IndexError):
        try:  # no /proc (not Linux): signal 0 only tells whether the pid exists
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True


def watch_driver(pid: int, interval_s: float = 0.2) -> None:
    """In a worker process: exit at once when the driver ``pid`` is gone (killed, crashed).

    A SIGKILLed driver cannot stop its workers, so each worker watches it and leaves no
    orphan behind writing runs; what a worker was writing is a hidden temporary, which the
    next write of that run removes.
    """
    if pid == os.getpid() or pid in _WATCHED:
        return
    _WATCHED.add(pid)
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent and _driver_alive(pid):
            time.sleep(interval_s)
        os._exit(1)  # no cleanup handlers: the driver that would read the result is gone

    threading.Thread(target=watch, name="biped-driver-watch", daemon=True).start()


_SHM_LEFTOVER = re.compile(r"sem\.loky-(\d+)-\w+|joblib_memmapping_folder_(\d+)_.+")


def clean_dead_sweeps(shm: Path = Path("/dev/shm")) -> int:
    """Remove the semaphores and memmap folders that killed sweeps (SIGKILL of the whole
    process group takes loky's resource tracker too) left in ``shm``: only this user's, only
    of drivers that are gone. Returns how many were removed."""
    try:
        entries = list(shm.iterdir())
    except OSError:
        return 0
    removed = 0
    for path in entries:
        m = _SHM_LEFTOVER.fullmatch(path.name)
        try:
            if m is None or path.lstat().st_uid != os.getuid():
                continue
            if _driver_alive(int(m[1] or m[2])):
                continue
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path)
            else:
                path.unlink()
            removed += 1
        except OSError:  # gone meanwhile, or not ours to remove after all
            continue
    return removed


def _watched_task(task: Task, command: str, driver_pid: int) -> int:
    """``run_task`` in a worker that stops when its driver is gone."""
    watch_driver(driver_pid)
    return run_task(task, command)


def _loky_outcomes(tasks: Sequence[Task], jobs: int, command: str) -> Iterator[TaskOutcome]:
    """Run tasks in loky worker processes, yielding each task's outcome as it finishes."""
    import joblib

    if jobs == 1:
        for task in tasks:  # in-process: no worker start-up, plain tracebacks
            yield TaskOutcome(ran=run_task(task, command))
        return
    clean_dead_sweeps()  # what killed sweeps left in shared memory
    driver = os.getpid()
    calls = [joblib.delayed(_watched_task)(task, command, driver) for task in tasks]
    for ran in joblib.Parallel(n_jobs=jobs, return_as="generator_unordered")(calls):
        yield TaskOutcome(ran=ran)


def execute_plan(
    tasks: Sequence[Task],
    jobs: int | None = None,
    engine: str = "loky",
    command: str = "",
    progress: Callable[[int, int], None] | None = None,
    address: str | None = None,
    on_failure: Callable[[TaskFailure], None] | None = None,
) -> SweepSummary:
    """Run every incomplete run of ``tasks``; ``progress(done, total)`` after each task.

    ``address`` is a Ray cluster's HOST:PORT for ``engine="ray"`` (None: ``RAY_ADDRESS`` if
    set, else a local Ray). A Ray task that fails goes to ``on_failure`` as it happens and
    into the summary; the others go on.
    """
    if engine not in ENGINES:
        raise SweepError(f"--engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    if jobs is not None and jobs < 1:
        raise SweepError(f"--jobs must be >= 1, got {jobs}")
    if address and engine != "ray":
        raise SweepError("--address needs --engine ray")
    total = sum(len(t) for t in tasks)
    todo, skipped = pending(tasks)
    log.info("sweep: %d runs, %d already complete, %d tasks to run", total, skipped, len(todo))
    if engine == "ray":
        outcomes = ray_outcomes(todo, jobs, command, address)
    else:
        outcomes = _loky_outcomes(todo, jobs or default_jobs(), command)
    done, ran, failed = skipped, 0, []
    if progress:
        progress(done, total)
    for outcome in outcomes:
        ran += outcome.ran
        if outcome.failure:
            failed.append(outcome.failure)
            log.info("%s", outcome.failure.line())
            if on_failure:
                on_failure(outcome.failure)
        # a learning run redone because its table was missing was counted as skipped too
        done = min(total, done + outcome.ran)
        if progress:
            progress(done, total)
    failed_runs = sum(f.runs for f in failed)
    return SweepSummary(
        total=total, skipped=total - ran - failed_runs, ran=ran, failed=tuple(failed)
    )
