"""Reliability classes 7-9 of issue 18: text that is not UTF-8, processes and shared memory,
walk tables, and Ray addresses.

- An argument that is not valid UTF-8 is refused up front (exit 2, one line, nothing made); a
  console that cannot show a character shows its escape instead of a traceback.
- Shared memory that killed sweeps left is removed by the next sweep (a live driver's kept).
- A damaged walk table is learned again (it said "relearn it"); a walk uses only tables of its
  own seed, so its records never depend on what ran before it.
- A Ray address is named and probed before Ray is asked: closed port, web server, black hole,
  ``ray://``, a port out of range and a garbage RAY_ADDRESS each get their own line.
"""

from __future__ import annotations

import os
import socket
import sqlite3
import subprocess
import sys
import threading
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path

import pytest

from biped_cli.experiments import ray_address
from biped_cli.experiments.parallel import clean_dead_sweeps
from biped_cli.locomotion.gait import THESIS_GAIT, scaled
from biped_cli.locomotion.trajectory import obtain_tables

ROOT = Path(__file__).resolve().parent.parent
LEARN = ("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q")


# 7. text that is not UTF-8

def test_an_argument_that_is_not_utf8_is_refused_up_front(tmp_path, cli, monkeypatch):
    monkeypatch.chdir(tmp_path)
    bad = os.fsdecode(b"bad\xff")  # what Python makes of such bytes in argv
    for args in ((*LEARN, "--results", bad), (*LEARN, "--store", bad + ".sqlite"),
                 ("detect", "--results", bad),
                 ("walk", "--robot", "thesis10", "--ball", "1.5", "0", "--results", bad)):
        code, out, err = cli(*args)
        assert code == 2, err
        assert "argument b'bad\\xff" in err and "is not valid UTF-8 text" in err
        assert len(err.splitlines()) == 1 and "Traceback" not in err
        assert list(tmp_path.iterdir()) == []


def test_a_console_that_cannot_show_a_path_escapes_it(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONIOENCODING": "ascii"}
    proc = subprocess.run([sys.executable, "-m", "biped_cli", *LEARN[:-1], "--results",
                           "résultats", "--store", "s.sqlite"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, encoding="ascii",
                          errors="strict", timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "wrote r\\xe9sultats/hip-learning-3" in proc.stdout
    assert "Traceback" not in proc.stderr
    assert (tmp_path / "résultats").is_dir()


# 8. processes, shared memory and walk tables

def _dead_pid() -> int:
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def test_shared_memory_of_killed_sweeps_is_removed_a_live_ones_kept(tmp_path):
    dead, live = _dead_pid(), os.getpid()
    (tmp_path / f"sem.loky-{dead}-ab12cd34").write_bytes(b"\0" * 32)
    (tmp_path / f"joblib_memmapping_folder_{dead}_9f8e_7d6c").mkdir()
    (tmp_path / f"joblib_memmapping_folder_{dead}_9f8e_7d6c" / "x.pkl").write_bytes(b"1")
    kept = [tmp_path / f"sem.loky-{live}-zz99yy88", tmp_path / "sem.other-1-a", tmp_path / "x"]
    for path in kept:
        path.write_bytes(b"")
    assert clean_dead_sweeps(tmp_path) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in kept)


def _same(a, b) -> bool:
    """Two walks' tables are equal: the same keys, Q values and chains."""
    return a.keys() == b.keys() and all(
        (a[k].q == b[k].q).all() and a[k].next_state == b[k].next_state for k in a)


def _damage_one_table(store: Path) -> None:
    with sqlite3.connect(store) as con:
        tid = con.execute("SELECT min(id) FROM lookup_tables").fetchone()[0]
        con.execute("UPDATE lookup_states SET optimal_action = 99 WHERE table_id = ?", (tid,))
    con.close()


def test_a_damaged_walk_table_is_learned_again(config, tmp_path):
    pattern, store = scaled(THESIS_GAIT, 1.6), tmp_path / "s.sqlite"
    first = obtain_tables(config, pattern, store, legs=("left",))
    _damage_one_table(store)
    again = obtain_tables(config, pattern, store, legs=("left",))
    assert (again.learned, again.reused) == (1, first.learned - 1)
    assert _same(again.tables, first.tables)  # the same seed learns the same table
    third = obtain_tables(config, pattern, store, legs=("left",))
    assert (third.learned, third.reused) == (0, first.learned)  # the damaged one was replaced


def test_a_walk_of_another_seed_learns_its_own_tables(config, tmp_path):
    import dataclasses

    pattern, store = scaled(THESIS_GAIT, 1.6), tmp_path / "s.sqlite"
    seed1 = dataclasses.replace(config, run=dataclasses.replace(config.run, seed=1))
    alone = obtain_tables(seed1, pattern, tmp_path / "alone.sqlite", legs=("left",))
    obtain_tables(config, pattern, store, legs=("left",))  # seed 0's tables first
    after = obtain_tables(seed1, pattern, store, legs=("left",))
    assert after.learned == alone.learned and after.reused == 0
    assert _same(after.tables, alone.tables)  # the same with or without seed 0's first
    assert obtain_tables(seed1, pattern, store, legs=("left",)).reused == alone.learned


# 9. Ray addresses

RAY = ("reproduce", "--engine", "ray", "--backend", "grid", "--study", "thesis", "--seeds",
       "1", "--no-report", "-q", "--workbooks", "none")


def _ray_line(cli, tmp_path, *extra) -> str:
    code, _, err = cli(*RAY, "--results", tmp_path / "r", *extra)
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Token authentication" not in err, err
    return err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_closed_port_is_nothing_answering(tmp_path, cli):
    port = _free_port()
    err = _ray_line(cli, tmp_path, "--address", f"127.0.0.1:{port}")
    assert f"nothing answers at 127.0.0.1:{port} (--address): connection refused" in err


def test_a_web_server_is_not_a_cluster(tmp_path, cli):
    class Quiet(BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = HTTPServer(("127.0.0.1", 0), Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        port = server.server_address[1]
        err = _ray_line(cli, tmp_path, "--address", f"127.0.0.1:{port}")
    finally:
        server.shutdown()
        server.server_close()
    assert f"127.0.0.1:{port} (--address) answers, but as a web server" in err


def test_a_black_hole_is_nothing_answering_in_time(tmp_path, cli, monkeypatch):
    monkeypatch.setattr(ray_address, "PROBE_TIMEOUT_S", 0.3)
    with socket.socket() as hole:  # listens, never accepts, never answers
        hole.bind(("127.0.0.1", 0))
        hole.listen(8)
        port = hole.getsockname()[1]
        err = _ray_line(cli, tmp_path, "--address", f"127.0.0.1:{port}")
    assert f"nothing answers at 127.0.0.1:{port} (--address) within 0.3 s" in err


@pytest.mark.parametrize(("address", "said"), [
    ("ray://127.0.0.1:10001", "is a Ray Client address"),
    ("127.0.0.1:99999", "port 99999 is not in 1..65535"),
    ("127.0.0.1", "is not HOST:PORT"),
    ("no-such-host.invalid:6379", "cannot resolve the host of no-such-host.invalid:6379"),
])
def test_bad_addresses_are_named(tmp_path, cli, address, said):
    assert said in _ray_line(cli, tmp_path, "--address", address)


def test_a_garbage_ray_address_is_named_not_none(tmp_path, cli, monkeypatch):
    monkeypatch.setenv("RAY_ADDRESS", "garbage")
    err = _ray_line(cli, tmp_path)
    assert "RAY_ADDRESS 'garbage' is not HOST:PORT" in err and "None" not in err


def test_an_http2_server_passes_the_probe():
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(1)
        port = server.getsockname()[1]

        def answer():
            conn, _ = server.accept()
            with conn:
                conn.recv(64)
                conn.sendall(b"\x00\x00\x00\x04\x00\x00\x00\x00\x00")  # an empty SETTINGS

        thread = threading.Thread(target=answer, daemon=True)
        thread.start()
        ray_address.probe("127.0.0.1", port, "--address")
        thread.join(5)
