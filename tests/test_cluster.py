"""The Ray engine: shipped run folders equal local ones, and a real two-node cluster.

The first tests need no Ray: a task run as a node runs it (temporary folder and store) and
written back by the driver gives the same folders and tables as a local run. The last one
starts a head (no CPUs for tasks) and a worker node that cannot see the driver's results.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import pytest
from ray_cluster import Cluster, env

from biped_cli.experiments.cluster import pack, run_shipped, tables_to_ship, unpack, write_back
from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.single import store_key
from biped_cli.experiments.sweep import SweepOptions, plan, to_run
from biped_cli.learning.records import EPISODES_CSV, QTABLES_CSV, STEPS_CSV, TIMING_COLUMNS
from biped_cli.learning.store import LookupStore

SMALL = dict(strides=(5, 10), joints=("hip",), workbooks="none", study="thesis")


def _records(folder: Path) -> dict[str, pd.DataFrame]:
    out = {}
    for name in (STEPS_CSV, EPISODES_CSV, QTABLES_CSV):
        df = pd.read_csv(folder / name)
        out[name] = df.drop(columns=[c for c in TIMING_COLUMNS if c in df.columns])
    return out


def _same_runs(a: Path, b: Path) -> None:
    """Same run folders (by name) with the same records, timing columns aside."""
    runs_a = sorted(p.parent.relative_to(a) for p in a.glob("seed-*/*/run.json"))
    runs_b = sorted(p.parent.relative_to(b) for p in b.glob("seed-*/*/run.json"))
    assert runs_a == runs_b and runs_a
    for rel in runs_a:
        for name, df in _records(a / rel).items():
            pd.testing.assert_frame_equal(df, _records(b / rel)[name], obj=f"{rel}/{name}")


def _ship(task) -> None:
    """What the Ray engine does with a task, without Ray: node side, then driver side."""
    todo = to_run(task)
    write_back(task, run_shipped(task, todo, tables_to_ship(task, todo), "biped test"))


def test_pack_then_unpack_is_the_same_folder(tmp_path):
    src = tmp_path / "run"
    (src / "sub").mkdir(parents=True)
    (src / "a.csv").write_text("x\n1\n")
    (src / "sub" / "b.bin").write_bytes(bytes(range(256)))
    unpack(pack(src), tmp_path / "out" / "run")
    assert pack(tmp_path / "out" / "run") == pack(src)
    assert not [p for p in (tmp_path / "out").iterdir() if p.name.startswith(".")]


def test_shipped_task_writes_what_a_local_run_writes(tmp_path, config):
    local = plan(config, SweepOptions(results=tmp_path / "local", **SMALL))
    shipped = plan(config, SweepOptions(results=tmp_path / "shipped", **SMALL))
    execute_plan(local, jobs=1)
    for task in shipped:
        _ship(task)
    _same_runs(tmp_path / "local", tmp_path / "shipped")
    for task in shipped:
        for spec in task:  # run.json and the store name the driver's folders, not the node's
            info = json.loads((spec.folder / "run.json").read_text())
            assert info["store"] == str(spec.store)
            if spec.phase == "execution":
                assert Path(info["table"]["run_dir"]).parent == spec.results
            else:
                key = store_key(spec.config, spec.joint)
                meta, _ = LookupStore(spec.store).find(key, spec.strides)
                assert meta["run_dir"] == str(spec.folder)


def test_a_partly_done_task_ships_the_tables_it_needs(tmp_path, config):
    tasks = plan(config, SweepOptions(results=tmp_path / "a", **SMALL))
    execute_plan(tasks, jobs=1)
    whole = {s.folder.name: _records(s.folder) for t in tasks for s in t}
    execution = [s for t in tasks for s in t if s.phase == "execution"]
    for spec in execution:
        shutil.rmtree(spec.folder)
    (task,) = tasks
    todo = to_run(task)
    assert [s.phase for s, run in zip(task, todo) if run] == ["execution"] * len(execution)
    assert [i for i, _ in tables_to_ship(task, todo)] == [0, 1]  # the learned tables
    _ship(task)
    assert not any(to_run(task))
    for spec in execution:
        for name, df in _records(spec.folder).items():
            pd.testing.assert_frame_equal(df, whole[spec.folder.name][name])


# --- a real two-node Ray cluster on this machine --------------------------------------------

try:
    import ray  # noqa: F401

    NO_CLUSTER = ""
except ImportError:
    NO_CLUSTER = "the cluster extra is not installed (pip install -e '.[test,cluster]')"
if not NO_CLUSTER and (os.geteuid() != 0 or not shutil.which("unshare")):
    NO_CLUSTER = "the worker node's private mount namespace needs root and unshare"


@pytest.fixture
def cluster(tmp_path):
    hidden = tmp_path / "driver"  # the driver's results go under here
    hidden.mkdir()
    (hidden / "marker").touch()  # the worker checks it cannot see this
    scratch = Path(tempfile.mkdtemp(prefix="rb", dir="/tmp"))  # Ray's sockets need short paths
    c = Cluster(hidden, scratch)
    try:
        c.wait_for_nodes(2)
        yield c
    finally:
        c.stop()
        shutil.rmtree(scratch, ignore_errors=True)


def _reproduce(results: Path, *engine: str, environ: dict | None = None) -> subprocess.Popen:
    args = ["--seeds", "1", "--backend", "grid", "--study", "thesis", "--workbooks", "none"]
    cmd = [sys.executable, "-m", "biped_cli", "reproduce", *engine, *args]
    return subprocess.Popen(
        [*cmd, "--no-report", "--results", str(results)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environ or env(),
    )  # fmt: skip


def _finish(proc: subprocess.Popen) -> tuple[int, str, str]:
    out, err = proc.communicate(timeout=120)
    return proc.returncode, out, err


def _folders(results: Path) -> list[Path]:
    return [p.parent for p in results.glob("seed-*/*/run.json") if p.parent.name[0] != "."]


@pytest.mark.cluster
@pytest.mark.skipif(bool(NO_CLUSTER), reason=NO_CLUSTER or "-")
def test_two_node_cluster_survives_a_lost_node_and_gives_the_loky_records(cluster, tmp_path):
    ray_engine = ("--engine", "ray", "--address", cluster.address)
    killed = cluster.hidden / "killed"
    proc = _reproduce(killed, *ray_engine, environ=cluster.env())
    deadline = time.monotonic() + 60
    while not _folders(killed) and time.monotonic() < deadline:  # the first task is back
        time.sleep(0.02)
    cluster.kill_worker()
    cluster.start_worker()
    code, out, err = _finish(proc)
    assert code == 1, err
    failures = [line for line in err.splitlines() if " failed on " in line]
    assert failures and all(line.startswith("biped: task ") for line in failures), err
    assert "tasks failed" in out and "rerun the same command" in out
    done = len(_folders(killed))
    assert 12 <= done < 36

    cluster.wait_for_nodes(2)
    loky = _reproduce(tmp_path / "loky", "--engine", "loky", "--jobs", "1")
    code, out, err = _finish(_reproduce(killed, *ray_engine, environ=cluster.env()))
    assert code == 0, err
    assert f"36 runs: {36 - done} ran, {done} already complete" in out
    assert _finish(loky)[0] == 0
    # the runs from before the kill and from the rerun are the runs a loky sweep writes
    _same_runs(tmp_path / "loky", killed)
