"""`biped report` over damaged or tampered run folders, and a report that cannot be written.

A damaged folder is skipped with one warning line naming it and counted in the report; the
report of the rest is still written. Files are read with a size limit and symlinks inside run
folders are not followed, so a symlink to /dev/zero costs nothing.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
from pathlib import Path

import pytest

from biped_cli.config import resolve
from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.sweep import SweepOptions, plan


@pytest.fixture(scope="module")
def one_run(tmp_path_factory) -> Path:
    """One seed of hip learning at 200 strides (the run Tables 9.7-9.12 read)."""
    results = tmp_path_factory.mktemp("intact")
    config = resolve(None, {"run": {"backend": "grid"}})
    opts = SweepOptions(results=results, seeds=1, strides=(200,), study="thesis",
                        joints=("hip",), workbooks="none", jobs=1)
    execute_plan(plan(config, opts), jobs=1)
    (run,) = [p.parent for p in results.rglob("run.json") if "-learning-" in p.parent.name]
    return run


def _json(folder: Path, change) -> None:
    path = folder / "run.json"
    info = json.loads(path.read_text())
    change(info)
    path.write_text(json.dumps(info))


def _link(target: str):
    def damage(path: Path) -> None:
        path.unlink()
        path.symlink_to(target)
    return damage


#: name -> how it damages a run folder
DAMAGES = {
    "runjson-no-joint": (lambda f: _json(f, lambda i: i.pop("joint"))),
    "runjson-strides-text": (lambda f: _json(f, lambda i: i.update(strides="200"))),
    "runjson-timings-list": (lambda f: _json(f, lambda i: i.update(timings_s=[]))),
    "runjson-garbage": (lambda f: (f / "run.json").write_bytes(b"\xff{[garbage")),
    "runjson-list": (lambda f: (f / "run.json").write_text("[1, 2]")),
    "runjson-devzero": (lambda f: _link("/dev/zero")(f / "run.json")),
    "episodes-empty": (lambda f: (f / "episodes.csv").write_text("")),
    "episodes-garbage": (lambda f: (f / "episodes.csv").write_bytes(bytes(range(256)) * 12)),
    "episodes-devzero": (lambda f: _link("/dev/zero")(f / "episodes.csv")),
    "episodes-short": (lambda f: (f / "episodes.csv").write_text(
        "\n".join((f / "episodes.csv").read_text().splitlines()[:50]) + "\n")),
    "episodes-text": (lambda f: (f / "episodes.csv").write_text(
        (f / "episodes.csv").read_text().replace("\n1,", "\nx,", 1))),
    "episodes-huge": (lambda f: os.truncate(f / "episodes.csv", 2**31)),
    "episodes-missing": (lambda f: (f / "episodes.csv").unlink()),
    "q-garbage": (lambda f: (f / "q_tables.csv").write_text("a,b\n1,2\n")),
    "q-devzero": (lambda f: _link("/dev/zero")(f / "q_tables.csv")),
    "q-fifo": (lambda f: ((f / "q_tables.csv").unlink(), os.mkfifo(f / "q_tables.csv"))),
    "steps-devzero": (lambda f: _link("/dev/zero")(f / "steps.csv")),
}


def test_damaged_folders_are_skipped_one_line_each(cli, tmp_path, one_run):
    results = tmp_path / "results"
    shutil.copytree(one_run, results / "seed-00" / one_run.name)
    for k, (name, damage) in enumerate(DAMAGES.items(), start=1):
        folder = results / name / one_run.name
        shutil.copytree(one_run, folder)
        _json(folder, lambda i, k=k: i.update(seed=1000 + k))  # a run of its own, not a copy
        damage(folder)
    walk = results / "walk-x1.00-y0.00-tampered"
    walk.mkdir()
    (walk / "run.json").write_text(json.dumps({"outcome": "reached", "trajectory": "tables",
                                               "guide": "sagittal", "strides": "many"}))
    code, out, err = cli("report", "--results", results, "--backend", "grid", "-q")
    lines = err.splitlines()
    assert code == 0, err
    assert "Traceback" not in err
    assert len(lines) == len(DAMAGES) + 1, err
    for name in [*DAMAGES, walk.name]:
        assert sum(name in line and "skipped damaged run folder" in line for line in lines) == 1
    md = (results / "report" / "report.md").read_text()
    assert f"{len(DAMAGES) + 1} damaged run folder(s) were skipped" in md
    assert "1 seed(s) of the thesis grid (0)" in md
    assert not [p for p in results.iterdir() if p.name.startswith(".")]


def test_a_report_that_fails_midway_leaves_the_last_one_whole(cli, tmp_path, one_run,
                                                               monkeypatch):
    results = tmp_path / "results"
    shutil.copytree(one_run, results / one_run.name)
    assert cli("report", "--results", results, "--backend", "grid", "-q")[0] == 0
    before = {p.name: p.read_bytes() for p in (results / "report").rglob("*") if p.is_file()}

    from biped_cli.report import build

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(build, "write_workbook", full)  # figures are written by then
    code, out, err = cli("report", "--results", results, "--backend", "grid", "-q")
    assert code == 4 and len(err.splitlines()) == 1 and "No space left" in err, err
    after = {p.name: p.read_bytes() for p in (results / "report").rglob("*") if p.is_file()}
    assert after == before
    assert not [p for p in results.iterdir() if p.name.startswith(".")]


def test_report_into_a_read_only_folder_is_exit_4(cli, tmp_path, one_run, monkeypatch):
    if os.geteuid() == 0:  # root writes into mode-555 folders: make the disk refuse instead
        from biped_cli import atomic

        def read_only(*args, **kwargs):
            raise OSError(errno.EROFS, "Read-only file system")

        monkeypatch.setattr(atomic.tempfile, "mkdtemp", read_only)
    results = tmp_path / "results"
    shutil.copytree(one_run, results / one_run.name)
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        code, out, err = cli("report", "--results", results, "--out", locked / "rep",
                             "--backend", "grid", "-q")
    finally:
        locked.chmod(0o755)
    assert code == 4 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert "rep" in err and list(locked.iterdir()) == []


def test_report_out_that_is_a_file_is_refused(cli, tmp_path, one_run):
    results = tmp_path / "results"
    shutil.copytree(one_run, results / one_run.name)
    target = tmp_path / "taken"
    target.write_text("mine")
    code, out, err = cli("report", "--results", results, "--out", target, "--backend", "grid")
    assert code == 4 and len(err.splitlines()) == 1 and target.read_text() == "mine", err
