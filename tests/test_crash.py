"""Real processes killed for real: no orphan workers, no half-written run, no race.

- SIGKILL of `biped reproduce` leaves no loky worker running (each watches its driver).
- SIGKILL of `biped learn` at every rename of its write path leaves either no run folder or a
  complete one, no stored table without its folder, and a rerun gives the records of an
  uninterrupted run.
- Many identical `biped learn` runs finishing together all succeed, into one folder.

The `learn` processes are forked from the test once its imports are warm (a fresh
interpreter spends seconds importing); they are real processes, killed by a real SIGKILL.
"""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from biped_cli.learning.records import TIMING_COLUMNS

ROOT = Path(__file__).resolve().parent.parent
LEARN = ("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q")


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}


def _biped(*args, **kwargs) -> subprocess.Popen:
    # no pipes: a surviving worker would hold them open, and reading them would wait for it
    kwargs = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, **kwargs}
    return subprocess.Popen([sys.executable, "-m", "biped_cli", *map(str, args)], cwd=ROOT,
                            env=_env(), **kwargs)


def _children() -> dict[int, int]:
    """pid -> parent pid of every process /proc shows."""
    out = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_bytes()
            except OSError:
                continue
            out[int(entry.name)] = int(stat.rsplit(b")", 1)[1].split()[1])
    return out


def _descendants(pid: int) -> set[int]:
    parents, found, todo = _children(), set(), [pid]
    while todo:
        p = todo.pop()
        kids = {c for c, pp in parents.items() if pp == p}
        todo += list(kids - found)
        found |= kids
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_bytes().rsplit(b")", 1)[1].split()[0]
    except OSError:
        return False
    return state != b"Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_sigkill_of_reproduce_leaves_no_worker(tmp_path):
    proc = _biped("reproduce", "--backend", "grid", "--seeds", "3", "--study", "thesis",
                  "--jobs", "2", "--workbooks", "none", "--no-report", "-q",
                  "--results", tmp_path / "results")
    workers: set[int] = set()
    deadline = time.monotonic() + 60
    while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
        workers = {p for p in _descendants(proc.pid)
                   if b"loky" in Path(f"/proc/{p}/cmdline").read_bytes()}
    assert len(workers) >= 2, "the sweep never started its workers"
    time.sleep(1.0)  # the workers are running tasks now
    everyone = _descendants(proc.pid)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 15
    while any(map(_alive, everyone)) and time.monotonic() < deadline:
        time.sleep(0.1)
    survivors = [p for p in everyone if _alive(p)]
    for p in survivors:  # what this test started, so a failure leaves no orphan behind
        os.kill(p, signal.SIGKILL)
    assert not survivors, "processes outlived the killed sweep"


def _fork_learn(results: Path, store: Path, kill_at: int = 0, after: bool = False) -> int:
    """`biped learn` in a forked child (imports already warm); its ``kill_at``-th rename
    (os.replace or os.rename) is a SIGKILL, just before it (or just after, ``after``)."""
    pid = os.fork()
    if pid:
        return pid
    code = 70
    try:  # the child never returns into pytest
        count = [0]

        def patched(real):
            def rename(*args, **kwargs):
                count[0] += 1
                if count[0] == kill_at and not after:
                    os.kill(os.getpid(), signal.SIGKILL)
                out = real(*args, **kwargs)
                if count[0] == kill_at and after:
                    os.kill(os.getpid(), signal.SIGKILL)
                return out
            return rename

        os.replace, os.rename = patched(os.replace), patched(os.rename)
        from biped_cli.cli.main import main

        code = main([*LEARN, "--results", str(results), "--store", str(store)])
    finally:
        os._exit(code)


def _wait(pid: int) -> int:
    """The child's exit code, or minus the signal that killed it."""
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


def _records(folder: Path) -> dict[str, pd.DataFrame]:
    out = {}
    for name in ("steps.csv", "episodes.csv", "q_tables.csv"):
        df = pd.read_csv(folder / name)
        out[name] = df.drop(columns=[c for c in TIMING_COLUMNS if c in df.columns])
    return out


def _stored_dirs(store: Path) -> list[str]:
    if not store.exists():
        return []
    with sqlite3.connect(store) as con:
        return [row[0] for row in con.execute("SELECT run_dir FROM lookup_tables")]


def _assert_consistent(results: Path, store: Path) -> None:
    """Either no run folder or a complete one; no stored table without its run folder."""
    runs = [p for p in results.iterdir() if not p.name.startswith(".")] if results.exists() else []
    assert len(runs) <= 1, runs
    for run in runs:
        info = json.loads((run / "run.json").read_text())
        assert info["status"] == "complete"
        assert {"steps.csv", "episodes.csv", "q_tables.csv"} <= {p.name for p in run.iterdir()}
    for run_dir in _stored_dirs(store):
        assert (Path(run_dir) / "run.json").is_file(), f"a table without its folder {run_dir}"


def test_sigkill_at_every_rename_of_learn(tmp_path, cli, monkeypatch):
    ref, renames = tmp_path / "ref", [0]
    real = os.replace

    def counted(*args, **kwargs):
        renames[0] += 1
        return real(*args, **kwargs)

    with monkeypatch.context() as m:  # an uninterrupted run, counting its renames
        m.setattr(os, "replace", counted)
        m.setattr(os, "rename", counted)
        assert cli(*LEARN, "--results", ref / "results", "--store", ref / "store.sqlite")[0] == 0
    assert renames[0] >= 5  # the run's files and its folder
    (reference,) = (ref / "results").iterdir()
    expected = _records(reference)
    cases = [(k, False) for k in range(1, renames[0] + 1)] + [(renames[0], True)]
    for i, (k, after) in enumerate(cases):
        results, store = tmp_path / f"case{i}" / "r", tmp_path / f"case{i}.sqlite"
        assert _wait(_fork_learn(results, store, k, after)) == -signal.SIGKILL, cases[i]
        _assert_consistent(results, store)
        code, out, err = cli(*LEARN, "--results", results, "--store", store)
        assert code == 0, (cases[i], err)
        _assert_consistent(results, store)
        entries = list(results.iterdir())
        assert [p.name for p in entries] == [reference.name], (cases[i], entries)
        assert not list(entries[0].rglob(".*")), cases[i]
        got = _records(entries[0])
        for name, df in expected.items():
            pd.testing.assert_frame_equal(got[name], df, obj=f"{name} after a kill at {k}")
        assert _stored_dirs(store) == [str(entries[0])]


def test_identical_runs_finishing_together_all_succeed(tmp_path, cli):
    results, store = tmp_path / "results", tmp_path / "store.sqlite"
    assert cli(*LEARN, "--results", tmp_path / "warm", "--store", tmp_path / "warm.sqlite")[0] == 0
    pids = [_fork_learn(results, store) for _ in range(8)]  # 8 processes at once
    assert [_wait(pid) for pid in pids] == [0] * 8
    entries = list(results.iterdir())
    assert len(entries) == 1 and not entries[0].name.startswith("."), entries
    _assert_consistent(results, store)
    assert not list(entries[0].rglob(".*"))
    assert _stored_dirs(store) == [str(entries[0])]
