"""The Ray engine: a sweep's tasks on a Ray cluster whose nodes share no disk with the driver.

A task runs where Ray places it, into a temporary results folder and lookup store on that
node, seeded with the tables its pending runs need from the driver's store. It sends back its
finished run folders (every file as bytes) and the tables it learned, through Ray's object
store. Only the driver writes under ``--results`` and into the stores: each run's folder
atomically, then its table, in the task's order — so an interrupted driver leaves exactly the
states a local run would, and a rerun resumes the same way. A task that fails (an error on its
node, or the node lost) is reported with its node and one line; the other tasks go on.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import re
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.experiments import ray_address
from biped_cli.experiments.runfolder import RUN_JSON, ensure_writable
from biped_cli.experiments.single import store_key
from biped_cli.experiments.sweep import RunSpec, SweepError, Task, run_task, to_run
from biped_cli.learning.lookup import LookupTable
from biped_cli.learning.store import Key, LookupStore

log = logging.getLogger(__name__)

Files = dict[str, bytes]  # a run folder: path relative to the folder -> contents


@dataclass(frozen=True)
class TaskFailure:
    """A task that did not finish: its first pending run, where it ran, the one-line error."""

    run: str
    node: str
    error: str
    runs: int  # how many of its runs were pending (none of them was written)

    def line(self) -> str:
        """``task <run> failed on <node>: <error>``."""
        return f"task {self.run} failed on {self.node}: {self.error}"


@dataclass(frozen=True)
class TaskOutcome:
    """How many runs a task ran, or why it failed."""

    ran: int
    failure: TaskFailure | None = None


# a learned table as the store keeps it: key, strides, seed, table
Entry = tuple[Key, int, int, LookupTable]


@dataclass(frozen=True)
class Shipped:
    """What a task sends back to the driver, by run index: the folders each run wrote (named
    relative to its results folder) and the tables it learned."""

    folders: tuple[tuple[int, str, Files], ...]
    tables: tuple[tuple[int, tuple[Entry, ...]], ...]


def pack(folder: Path) -> Files:
    """Every file under ``folder`` as bytes, keyed by its path relative to ``folder``."""
    folder = Path(folder)
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def unpack(files: Files, target: Path) -> None:
    """Write ``files`` as the folder ``target``, atomically (whole or not at all)."""
    ensure_writable(Path(target).parent)
    with atomic_dir(target) as tmp:
        for rel, data in files.items():
            path = tmp / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)


_NODE_IN_ERROR = re.compile(r"Node IP: ([^,\s]+), node ID: ([0-9a-f]+)")


def _one_line(exc: BaseException) -> str:
    """The error's class and first sentence (Ray's messages go on with advice for its CLI)."""
    lines = str(exc).strip().splitlines()
    first = lines[0].split(". ")[0].rstrip(".") if lines else ""
    name = type(exc).__name__
    return first if first.startswith(name) else f"{name}: {first}"


def _lost(task: Task, todo: Sequence[bool], exc: BaseException) -> TaskFailure:
    """A task whose node (or worker, or result) was lost, with the node when Ray names it."""
    found = _NODE_IN_ERROR.search(str(exc))
    node = f"node {found[1]} ({found[2][:8]}), lost" if found else "a lost node"
    return TaskFailure(_first_run(task, todo), node, _one_line(exc), sum(todo))


def _node() -> str:
    import ray

    ctx = ray.get_runtime_context()
    return f"node {ray.util.get_node_ip_address()} ({ctx.get_node_id()[:8]})"


def _local(task: Task, where: Path) -> Task:
    """The task with its folders and store moved under ``where`` (node-local)."""
    return tuple(
        dataclasses.replace(s, results=where / "results", store=where / "lookup.sqlite")
        for s in task
    )


def _driver_paths(files: Files, spec: RunSpec, local: RunSpec) -> Files:
    """run.json with the node's temporary folder and store replaced by the driver's."""
    if RUN_JSON not in files:  # a walk's sighting folder
        return files
    text = files[RUN_JSON].decode("utf-8")
    for node_path, driver_path in ((local.results, spec.results), (local.store, spec.store)):
        text = text.replace(str(node_path), str(driver_path))
    return {**files, RUN_JSON: text.encode("utf-8")}


def _table(spec: RunSpec) -> LookupTable:
    """The table a spec's learning run stored (it is there: the run or ``to_run`` checked)."""
    found = LookupStore(spec.store).find(store_key(spec.config, spec.joint), spec.strides)
    if found is None:
        raise SweepError(f"no table of {spec.folder.name} in {spec.store}")
    return found[1]


def _learned(spec: RunSpec) -> tuple[Entry, ...]:
    """The tables a run put in its (node-local) store: a learning run's one, a walk's all."""
    if spec.phase == "learning":
        return ((store_key(spec.config, spec.joint), spec.strides, spec.config.run.seed,
                 _table(spec)),)
    if spec.phase != "walk":
        return ()
    store, entries = LookupStore(spec.store), []
    for row in store.keys():
        key = Key(row["scenario"], row["joint"], row["leg"], row["fingerprint"])
        found = store.find(key, row["strides"], row["seed"])
        entries.append((key, row["strides"], row["seed"], found[1]))
    return tuple(entries)


def _packed(spec: RunSpec, local: RunSpec) -> tuple[tuple[str, Files], ...]:
    """The folders a run wrote on the node, named relative to its results folder."""
    return tuple((out.relative_to(local.results).as_posix(),
                  _driver_paths(pack(out), spec, local))
                 for out in local.outputs if out.is_dir())


def run_shipped(
    task: Task, todo: Sequence[bool], tables: Sequence[tuple[int, LookupTable]], command: str
) -> Shipped:
    """On a node: run a task's pending runs in a temporary folder and return what they made."""
    with tempfile.TemporaryDirectory(prefix="biped-task-") as tmp:
        local = _local(task, Path(tmp))
        for i, table in tables:  # what the pending execution runs follow
            spec = local[i]
            key = store_key(spec.config, spec.joint)
            LookupStore(spec.store).save(
                key, spec.strides, table, spec.config.run.seed, str(task[i].folder)
            )
        run_task(local, command, todo)
        ran = [i for i, run in enumerate(todo) if run]
        folders = tuple((i, name, files) for i in ran
                        for name, files in _packed(task[i], local[i]))
        learned = tuple((i, _learned(local[i])) for i in ran)
    return Shipped(folders=folders, tables=learned)


def _on_node(task: Task, todo, tables, command: str) -> Shipped | TaskFailure:
    """The Ray task: ``run_shipped``, with an error turned into a failure naming the node."""
    try:
        return run_shipped(task, todo, tables, command)
    except Exception as exc:  # reported on the driver; the rest of the sweep goes on
        return TaskFailure(_first_run(task, todo), _node(), _one_line(exc), sum(todo))


def _first_run(task: Task, todo: Sequence[bool]) -> str:
    return next(s.folder.name for s, run in zip(task, todo) if run)


def tables_to_ship(task: Task, todo: Sequence[bool]) -> list[tuple[int, LookupTable]]:
    """The driver's tables of a task's done learning runs, when an execution run is pending."""
    if not any(run and s.phase == "execution" for s, run in zip(task, todo)):
        return []
    return [
        (i, _table(spec))
        for i, (spec, run) in enumerate(zip(task, todo))
        if spec.phase == "learning" and not run
    ]


def write_back(task: Task, shipped: Shipped) -> None:
    """On the driver: each shipped run's folders (atomically), then its tables, in task order."""
    folders: dict[int, list[tuple[str, Files]]] = {}
    for i, name, files in shipped.folders:
        folders.setdefault(i, []).append((name, files))
    tables = dict(shipped.tables)
    for i in sorted(set(folders) | set(tables)):
        spec = task[i]
        for name, files in folders.get(i, ()):
            unpack(files, spec.results / name)
        for key, strides, seed, table in tables.get(i, ()):
            LookupStore(spec.store).save(key, strides, table, seed, str(spec.folder))


def _ray(local: bool):
    """Ray, imported; a local one keeps to loopback (nothing else is to join it)."""
    if local:  # read once, when Ray is first imported; otherwise Ray picks the outward address
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
    try:
        import ray
    except ImportError:
        raise SweepError(
            "--engine ray needs Ray; install it with `pip install 'biped[cluster]'`"
        ) from None
    return ray


def _connect(ray, address: str | None, jobs: int | None, where: str) -> bool:
    """Join the cluster at ``address`` (None: a new local Ray; ``where`` names it in
    messages); True if new."""
    if ray.is_initialized():
        return False
    local = {"num_cpus": jobs} if address is None and jobs else {}
    try:
        ray.init(address=address, include_dashboard=False, log_to_driver=False, **local)
    except (ConnectionError, ValueError, RuntimeError) as exc:
        hint = AUTH_HINT if type(exc).__name__ == "AuthenticationError" else ""
        raise SweepError(
            f"cannot join the Ray cluster at {where}: {_one_line(exc)}{hint}"
        ) from None
    return True


#: what a driver refused by a token-authenticated cluster needs (README "Running on a cluster")
AUTH_HINT = ("; copy the cluster's token (`ray get-auth-token` on the head) to ~/.ray/auth_token "
             "here, or to a file RAY_AUTH_TOKEN_PATH names")


# size: the driver's loop (submit within the limit, wait, write back, report) reads best whole
def ray_outcomes(
    tasks: Sequence[Task], jobs: int | None, command: str, address: str | None
) -> Iterator[TaskOutcome]:
    """Run tasks on Ray, at most ``jobs`` at once (None: as many as the cluster takes)."""
    if not tasks:
        return
    address, where = ray_address.checked(address)  # named and probed before Ray is asked
    ray = _ray(local=address is None)
    started = _connect(ray, address, jobs, where)
    remote = ray.remote(num_cpus=1, max_retries=0)(_on_node)
    queue, running = list(tasks), {}
    limit = jobs or len(tasks)
    try:
        while queue or running:
            while queue and len(running) < limit:
                task = queue.pop(0)
                todo = to_run(task)
                ref = remote.remote(task, todo, tables_to_ship(task, todo), command)
                running[ref] = (task, todo)
            (ref,), _ = ray.wait(list(running), num_returns=1)
            task, todo = running.pop(ref)
            try:
                result = ray.get(ref)
            except ray.exceptions.RayError as exc:  # the node, its worker or the result lost
                result = _lost(task, todo, exc)
            if isinstance(result, TaskFailure):
                yield TaskOutcome(ran=0, failure=result)
                continue
            write_back(task, result)
            yield TaskOutcome(ran=sum(todo))
    finally:
        if started:
            ray.shutdown()
