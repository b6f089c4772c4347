"""A store is born whole or not at all; a half-born one is re-created; busy is not corrupt.

- SIGKILL at every SQL statement and every rename/link/unlink of a store's birth (in a forked
  child, as tests/test_crash.py does for run folders) leaves no store or a complete one, and
  the next save succeeds and leaves no temporary behind.
- A store an older biped left half-born (its tables, no marks, no rows) is re-created.
- A store locked by another writer is "locked" (exit 6), a path that cannot be opened is
  "cannot open" (exit 3), and only a file that is not a store says "move it away".
"""

from __future__ import annotations

import os
import signal
import sqlite3

import numpy as np
import pytest

from biped_cli.errors import StoreBusyError, StoreError
from biped_cli.learning import storefile
from biped_cli.learning.lookup import from_learning
from biped_cli.learning.store import Key, LookupStore

KEY = Key("default", "hip", "left", "abc")
HIP = ("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q")


def _table():
    q = np.arange(42, dtype=float).reshape(21, 2)
    return from_learning(q, {s: s + 1 for s in range(20)}, np.linspace(-45, 45, 21))


def _steps_of_a_birth(tmp_path) -> int:
    """How many kill points (SQL statements and file renames) a first save has."""
    count = [0]
    real_connect, real = sqlite3.connect, (os.link, os.replace, os.unlink)

    def connect(*args, **kwargs):
        con = real_connect(*args, **kwargs)
        con.set_trace_callback(lambda _sql: count.__setitem__(0, count[0] + 1))
        return con

    def counted(fn):
        def call(*args, **kwargs):
            count[0] += 1
            return fn(*args, **kwargs)
        return call

    mp = pytest.MonkeyPatch()
    with mp.context() as m:
        m.setattr(storefile.sqlite3, "connect", connect)
        m.setattr(os, "link", counted(real[0]))
        m.setattr(os, "replace", counted(real[1]))
        m.setattr(os, "unlink", counted(real[2]))
        LookupStore(tmp_path / "count" / "s.sqlite").save(KEY, 3, _table(), 0, "r")
    return count[0]


def _fork_save(path, kill_at: int) -> int:
    """Save one table into a new store in a forked child, SIGKILLed at its kill_at-th step."""
    pid = os.fork()
    if pid:
        return pid
    try:
        count = [0]

        def step(*_):
            count[0] += 1
            if count[0] == kill_at:
                os.kill(os.getpid(), signal.SIGKILL)

        real_connect = sqlite3.connect

        def connect(*args, **kwargs):
            con = real_connect(*args, **kwargs)
            con.set_trace_callback(step)
            return con

        def before(fn):
            def call(*args, **kwargs):
                step()
                return fn(*args, **kwargs)
            return call

        storefile.sqlite3.connect = connect  # the child's own module: it never returns
        os.link, os.replace, os.unlink = before(os.link), before(os.replace), before(os.unlink)
        LookupStore(path).save(KEY, 3, _table(), 0, "r")
    finally:
        os._exit(0)


def test_sigkill_at_every_step_of_a_birth_leaves_no_store_or_a_whole_one(tmp_path):
    steps = _steps_of_a_birth(tmp_path)
    assert steps >= 8  # the schema's statements, the marks, the link, the save's rows
    for k in range(1, steps + 1):
        path = tmp_path / f"case{k}" / "store.sqlite"
        path.parent.mkdir()
        _, status = os.waitpid(_fork_save(path, k), 0)
        assert os.waitstatus_to_exitcode(status) == -signal.SIGKILL, k
        if path.exists():  # whole: ours, of this schema, opens for reading
            with sqlite3.connect(path) as con:
                assert con.execute("PRAGMA application_id").fetchone()[0] == storefile.APP_ID
            con.close()
            LookupStore(path).keys()
        LookupStore(path).save(KEY, 3, _table(), 0, "r")  # the next run just works
        assert LookupStore(path).find(KEY, 3, 0) is not None, k
        assert sorted(p.name for p in path.parent.iterdir()) == ["store.sqlite"], k


@pytest.mark.parametrize("made", ["whole schema", "first table only", "empty file"])
def test_a_half_born_store_of_an_older_biped_is_recreated(tmp_path, made):
    path = tmp_path / "s.sqlite"
    if made == "empty file":
        path.write_bytes(b"")
    else:
        script = storefile.SCHEMA if made == "whole schema" else storefile.SCHEMA.split(";")[0]
        with sqlite3.connect(path) as con:  # what the old birth left: no application_id
            con.executescript(script)
        con.close()
    store = LookupStore(path)
    store.check()
    store.save(KEY, 3, _table(), 0, "r")
    assert store.find(KEY, 3, 0)[0]["seed"] == 0


def test_our_tables_with_rows_but_no_marks_are_not_ours_to_drop(tmp_path):
    path = tmp_path / "s.sqlite"
    with sqlite3.connect(path) as con:
        con.executescript(storefile.SCHEMA)
        con.execute("INSERT INTO lookup_tables VALUES (1,'a','b','c','d',1,1,1,0,'r','t')")
    con.close()
    before = path.read_bytes()
    with pytest.raises(StoreError, match="not a biped lookup store"):
        LookupStore(path).check()
    assert path.read_bytes() == before


def test_a_half_born_store_lets_learn_run(tmp_path, cli):
    path = tmp_path / "s.sqlite"
    with sqlite3.connect(path) as con:
        con.executescript(storefile.SCHEMA)
    con.close()
    code, _, err = cli(*HIP, "--results", tmp_path / "r", "--store", path)
    assert code == 0, err


def _hold_lock(path):
    LookupStore(path).save(KEY, 3, _table(), 0, "r")
    con = sqlite3.connect(path, isolation_level=None)
    con.execute("BEGIN EXCLUSIVE")
    return con


def test_a_locked_store_is_busy_not_corrupt(tmp_path, monkeypatch):
    path = tmp_path / "s.sqlite"
    holder = _hold_lock(path)
    monkeypatch.setattr(storefile, "BUSY_TIMEOUT_S", 0.2)
    try:
        for call in (lambda s: s.check(), lambda s: s.find(KEY),
                     lambda s: s.save(KEY, 3, _table(), 1, "r"), lambda s: s.keys()):
            with pytest.raises(StoreBusyError, match="locked by another process") as info:
                call(LookupStore(path))
            assert "move it away" not in str(info.value)
            assert f"held by pid {os.getpid()} (this process)" in str(info.value)
    finally:
        holder.close()
    assert LookupStore(path).find(KEY, 3, 0) is not None  # nothing was harmed


@pytest.mark.parametrize("command", ["learn", "execute", "walk"])
def test_commands_say_busy_with_exit_6(tmp_path, cli, monkeypatch, command):
    path = tmp_path / "s.sqlite"
    holder = _hold_lock(path)
    monkeypatch.setattr(storefile, "BUSY_TIMEOUT_S", 0.2)
    args = {"learn": HIP, "execute": ("execute", *HIP[1:]),
            "walk": ("walk", "--robot", "thesis10", "--ball", "1.5", "0", "-q")}[command]
    try:
        code, _, err = cli(*args, "--results", tmp_path / "r", "--store", path)
    finally:
        holder.close()
    assert code == StoreBusyError.exit_code == 6, err
    assert f"lookup store {path} is locked by another process" in err
    assert "move it away" not in err and len(err.splitlines()) == 1


def test_a_path_that_cannot_be_opened_is_not_called_foreign(tmp_path, cli):
    long = tmp_path / ("d" * 200) / ("d" * 200) / ("x" * 250)
    deep = tmp_path.joinpath(*["d" * 250] * 20) / "s.sqlite"  # over PATH_MAX
    for path in (long.with_name("y" * 300), deep):
        code, _, err = cli(*HIP, "--results", tmp_path / "r", "--store", path)
        assert code == 3, err
        assert "cannot" in err and "move it away" not in err, err
        assert len(err.splitlines()) == 1


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads and writes whatever the mode says")
def test_a_wal_store_on_a_read_only_folder_cannot_be_opened(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    path = folder / "s.sqlite"
    LookupStore(path).save(KEY, 3, _table(), 0, "r")
    with sqlite3.connect(path) as con:
        con.execute("PRAGMA journal_mode = WAL")
    con.close()
    folder.chmod(0o555)
    try:
        with pytest.raises(StoreError) as info:
            LookupStore(path).find(KEY)
    finally:
        folder.chmod(0o755)
    assert "cannot" in str(info.value) and "move it away" not in str(info.value)


def test_a_new_store_has_an_ordinary_files_mode(tmp_path):
    mask = os.umask(0o022)
    try:
        path = tmp_path / "s.sqlite"
        LookupStore(path).save(KEY, 3, _table(), 0, "r")
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644
