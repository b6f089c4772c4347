"""Sighting folders are atomic like run folders; dead writers' leftovers go where runs write.

- SIGKILL of `biped detect` at every rename of its write path leaves no `detect-*` folder or a
  complete one, and the next run leaves no hidden temporary.
- SIGTERM at the same points is handled like Ctrl-C: exit 143 and no temporary left at all.
- A full disk or Ctrl-C midway leaves no sighting folder and no temporary.
- Leftovers of dead writers of *other* targets (a hidden workbook temporary, a `.walk-*`
  folder, a parked `.old` folder) are cleared, or put back, by the next run into the same
  results folder; a live writer's are left alone.

Children are forked from the test once its imports are warm, and killed by real signals.
"""

from __future__ import annotations

import errno
import os
import signal
import subprocess
from pathlib import Path

import pytest

DETECT = ("detect", "-q")
SIGHTING = {"scene.png", "detection.json", "Detection.xlsx", "fig9_8_reference_points.png",
            "fig9_9_scene_points.png", "fig9_10_matches.png", "fig9_11_detected.png"}


def _fork(args, sig: int, at: int) -> int:
    """``biped ARGS`` in a forked child that sends itself ``sig`` just before its at-th rename."""
    pid = os.fork()
    if pid:
        return pid
    code = 70
    try:
        count = [0]

        def patched(real):
            def rename(*a, **kw):
                count[0] += 1
                if count[0] == at:
                    os.kill(os.getpid(), sig)
                return real(*a, **kw)
            return rename

        os.replace, os.rename = patched(os.replace), patched(os.rename)
        from biped_cli.cli.main import main

        code = main(list(map(str, args)))
    finally:
        os._exit(code)


def _wait(pid: int) -> int:
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


def _renames(cli, monkeypatch, results) -> int:
    count, real = [0], os.replace

    def counted(*a, **kw):
        count[0] += 1
        return real(*a, **kw)

    with monkeypatch.context() as m:
        m.setattr(os, "replace", counted)
        m.setattr(os, "rename", counted)
        assert cli(*DETECT, "--results", results)[0] == 0
    return count[0]


def _sightings(results: Path) -> list[Path]:
    return [p for p in results.iterdir() if not p.name.startswith(".")] if results.exists() else []


def test_sigkill_at_every_rename_of_a_sighting(tmp_path, cli, monkeypatch):
    renames = _renames(cli, monkeypatch, tmp_path / "ref")
    assert renames >= 5  # the figures and the folder
    for k in range(1, renames + 1):
        results = tmp_path / f"case{k}"
        assert _wait(_fork((*DETECT, "--results", results), signal.SIGKILL, k)) == -9, k
        for folder in _sightings(results):  # none, or a whole one
            assert {p.name for p in folder.iterdir()} == SIGHTING, (k, folder)
        assert cli(*DETECT, "--results", results)[0] == 0
        (folder,) = _sightings(results)
        assert {p.name for p in folder.iterdir()} == SIGHTING
        assert not list(results.rglob(".*")), (k, list(results.rglob(".*")))


def test_sigterm_at_every_rename_leaves_nothing_behind(tmp_path, cli, monkeypatch):
    renames = _renames(cli, monkeypatch, tmp_path / "ref")
    for k in range(1, renames + 1):
        results = tmp_path / f"case{k}"
        assert _wait(_fork((*DETECT, "--results", results), signal.SIGTERM, k)) == 143, k
        assert not list(results.rglob(".*")), (k, list(results.rglob(".*")))
        assert _sightings(results) == [], k


def _dead_pid() -> int:
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def test_dead_writers_leftovers_are_cleared_where_the_next_run_writes(tmp_path, cli):
    results = tmp_path / "results"
    parked = results / f".walk-earlier.old-{_dead_pid()}"
    parked.mkdir(parents=True)
    (parked / "run.json").write_text("{}\n")
    dead = [results / f".Detection.xlsx.{_dead_pid()}.abc123.tmp",
            results / f".walk-tables-x1.50.{_dead_pid()}.k2j_x9.tmp"]
    dead[0].write_bytes(b"PK")
    dead[1].mkdir()
    (dead[1] / "ticks.csv").write_text("t\n")
    live = results / f".learn-hip.{os.getppid()}.zz.tmp"  # the test runner's parent: alive
    live.write_text("")
    code, _, err = cli("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q",
                       "--results", results, "--store", tmp_path / "s.sqlite")
    assert code == 0, err
    assert not any(p.exists() for p in dead)
    assert (results / "walk-earlier" / "run.json").is_file()  # the parked complete folder
    assert live.exists()


def test_a_rerun_of_a_sweep_target_clears_a_hidden_workbook_temporary(tmp_path, cli):
    results = tmp_path / "results"
    assert cli(*DETECT, "--results", results)[0] == 0
    (folder,) = _sightings(results)
    stale = folder / f".Detection.xlsx.{_dead_pid()}.qq.tmp"  # an older biped's leftover
    stale.write_bytes(b"PK")
    assert cli(*DETECT, "--results", results)[0] == 0
    assert not stale.exists() and {p.name for p in folder.iterdir()} == SIGHTING


@pytest.mark.parametrize(("fault", "code", "said"), [
    (OSError(errno.ENOSPC, "No space left on device"), 4, "No space left on device"),
    (KeyboardInterrupt(), 130, "interrupted; no partial outputs were kept"),
])
def test_a_full_disk_or_ctrl_c_midway_leaves_no_sighting(tmp_path, cli, monkeypatch, fault,
                                                         code, said):
    from biped_cli.vision import drawing

    def midway(*args, **kwargs):  # scene.png is written by then
        raise fault

    monkeypatch.setattr(drawing, "draw_all", midway)
    results = tmp_path / "results"
    got, _, err = cli(*DETECT, "--results", results)
    assert got == code and said in err and len(err.splitlines()) == 1, err
    assert _sightings(results) == [] and not list(results.rglob(".*"))
