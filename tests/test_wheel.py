"""The built wheel, installed in a fresh venv and run outside the repository, behaves exactly
like the checkout: the same records from a physics run and the same detection.

The fresh venv gets the wheel alone (``--no-deps``); its third-party packages come from the
test venv's site-packages through a path file, which, unlike a site directory, does not run
the checkout's editable-install hook. So ``biped_cli`` is imported from the wheel only.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pandas as pd
import pytest

from biped_cli.learning.columns import TIMING_COLUMNS

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.slow


def _run(cmd, cwd, **kw):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300,
                          **kw)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(biped executable of a fresh venv holding the built wheel, a folder outside the repo)."""
    work = tmp_path_factory.mktemp("wheel")
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(work),
                  str(ROOT)], cwd=work)
    if built.returncode != 0:
        pytest.fail(f"wheel build failed: {built.stderr[-2000:]}")
    wheel = next(work.glob("biped-*.whl"))
    # no pip of its own (ensurepip costs ~4 s CPU): the test venv's pip (>= 22.3, --python;
    # the Makefile upgrades it) installs into it
    venv.EnvBuilder(with_pip=False).create(work / "venv")
    py = work / "venv" / "bin" / "python"
    site = _run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                cwd=work).stdout.strip()
    (Path(site) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    inst = _run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                 "--no-index", str(wheel)], cwd=work)
    assert inst.returncode == 0, inst.stderr
    where = _run([str(py), "-c", "import biped_cli; print(biped_cli.__file__)"], cwd=work)
    assert str(ROOT) not in where.stdout and "site-packages" in where.stdout, where.stdout
    outside = work / "elsewhere"
    outside.mkdir()
    return work / "venv" / "bin" / "biped", outside


def _records(folder: Path) -> pd.DataFrame:
    steps = pd.read_csv(folder / "steps.csv")
    return steps.drop(columns=[c for c in TIMING_COLUMNS if c in steps.columns])


def test_wheel_learns_the_same_physics_records_outside_the_repo(installed, tmp_path):
    biped, outside = installed
    args = ["learn", "--joint", "hip", "--strides", "3", "-q", "--results"]
    wheel_run = _run([str(biped), *args, str(outside / "results")], cwd=outside)
    assert wheel_run.returncode == 0, wheel_run.stderr
    repo_run = _run([sys.executable, "-m", "biped_cli", *args, str(tmp_path / "results")],
                    cwd=ROOT)
    assert repo_run.returncode == 0, repo_run.stderr
    (a,) = (outside / "results").glob("hip-learning-3-*")
    (b,) = (tmp_path / "results").glob("hip-learning-3-*")
    assert a.name == b.name  # same configuration fingerprint
    pd.testing.assert_frame_equal(_records(a), _records(b))
    assert "measured_deg" in _records(a).columns  # the physics backend really ran


def test_wheel_detects_the_same_ball_outside_the_repo(installed, tmp_path):
    biped, outside = installed
    args = ["detect", "--ball", "1.5", "0", "-q", "--results"]
    wheel_run = _run([str(biped), *args, str(outside / "det")], cwd=outside)
    assert wheel_run.returncode == 0, wheel_run.stderr
    repo_run = _run([sys.executable, "-m", "biped_cli", *args, str(tmp_path / "det")], cwd=ROOT)
    assert repo_run.returncode == 0, repo_run.stderr
    (a,) = (outside / "det").glob("detect-*/detection.json")
    (b,) = (tmp_path / "det").glob("detect-*/detection.json")
    da, db = json.loads(a.read_text()), json.loads(b.read_text())
    assert da["camera"]["eye"] == db["camera"]["eye"]
    assert da["detection"]["centre_px"] == db["detection"]["centre_px"]
    assert da["localization"] == db["localization"]
