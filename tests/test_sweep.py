"""`biped reproduce`: the plan, resuming a killed sweep, and one-line errors."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest
from conftest import ROOT

from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.runfolder import read_run
from biped_cli.experiments.sweep import STRIDES, SweepError, SweepOptions, plan
from biped_cli.learning.records import EPISODES_CSV, QTABLES_CSV, STEPS_CSV, TIMING_COLUMNS

SMALL = dict(strides=(5, 10), joints=("hip", "knee"), workbooks="none")

# Runs a small sweep in its own process; each run is slowed so the test can kill it midway.
SCRIPT = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from biped_cli.experiments import parallel, sweep
    from biped_cli.config import resolve

    slow = float(sys.argv[2])
    inner = sweep._run_one
    def run_one(spec, command):
        inner(spec, command)
        time.sleep(slow)
    sweep._run_one = run_one
    cfg = resolve(None, {"run": {"backend": "grid"}})
    opts = sweep.SweepOptions(results=Path(sys.argv[1]), seeds=2, study="thesis", jobs=1,
                              strides=(5, 10), joints=("hip", "knee"), workbooks="none")
    parallel.execute_plan(sweep.plan(cfg, opts), jobs=1)
    """
)


def _sweep(results: Path, slow: float = 0.0) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-c", SCRIPT, str(results), str(slow)], env=env)


def _complete(results: Path) -> list[Path]:
    """Complete run folders (a killed run's hidden temporary folder is not one)."""
    return sorted(
        p.parent
        for p in results.glob("seed-*/*/run.json")
        if not p.parent.name.startswith(".") and read_run(p.parent)["status"] == "complete"
    )


def _records(folder: Path) -> dict[str, pd.DataFrame]:
    out = {}
    for name in (STEPS_CSV, EPISODES_CSV, QTABLES_CSV):
        df = pd.read_csv(folder / name)
        out[name] = df.drop(columns=[c for c in TIMING_COLUMNS if c in df.columns])
    return out


def test_plan_covers_the_thesis_grid(config):
    tasks = plan(config, SweepOptions(seeds=2, study="thesis"))
    runs = [s for t in tasks for s in t]
    assert len(runs) == 2 * 3 * len(STRIDES) * 2
    assert {(s.joint, s.phase, s.strides) for s in runs} == {
        (j, p, n)
        for j in ("hip", "knee", "ankle")
        for p in ("learning", "execution")
        for n in STRIDES
    }
    for task in tasks:  # a joint learns before it executes, with one store per task
        phases = [s.phase for s in task]
        assert phases == sorted(phases, key=("learning", "execution").index)
        assert len({s.store for s in task}) == 1
    assert len({t[0].store for t in tasks}) == len(tasks)


def test_workbooks_first_seed_only_by_default(config):
    runs = [s for t in plan(config, SweepOptions(seeds=3, study="thesis")) for s in t]
    assert {s.config.run.seed for s in runs if s.workbooks} == {0}
    runs = [
        s for t in plan(config, SweepOptions(seeds=2, study="thesis", workbooks="none")) for s in t
    ]
    assert not any(s.workbooks for s in runs)


def test_forgetting_study_shares_the_identical_thesis_run_once(config):
    both = [s for t in plan(config, SweepOptions(seeds=1, forgetting_seeds=2)) for s in t]
    folders = [s.folder for s in both]
    assert len(folders) == len(set(folders))
    # 36 grid runs + 2 seeds x 3 variants x 3 scenarios, minus seed 0's thesis/static hip-200
    assert len(both) == 36 + 18 - 1


def test_killed_sweep_resumes_to_the_same_records(tmp_path):
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    assert _sweep(whole).wait(timeout=120) == 0
    proc = _sweep(killed, slow=0.3)
    deadline = time.monotonic() + 60
    while len(_complete(killed)) < 3 and time.monotonic() < deadline:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    partial = {p: read_run(p)["started"] for p in _complete(killed)}
    expected = _complete(whole)
    assert 3 <= len(partial) < len(expected)

    assert _sweep(killed).wait(timeout=120) == 0
    resumed = _complete(killed)
    assert [p.relative_to(killed) for p in resumed] == [p.relative_to(whole) for p in expected]
    for a, b in zip(expected, resumed):
        for name, df in _records(a).items():
            pd.testing.assert_frame_equal(df, _records(b)[name], obj=f"{b.name}/{name}")
    # the runs finished before the kill were kept, not redone
    assert {p: read_run(p)["started"] for p in partial} == partial


def test_rerun_skips_complete_runs(tmp_path, config):
    tasks = plan(config, SweepOptions(results=tmp_path, seeds=1, study="thesis", **SMALL))
    first = execute_plan(tasks, jobs=1)
    assert (first.ran, first.skipped) == (8, 0)
    seen = []
    again = execute_plan(tasks, jobs=1, progress=lambda done, total: seen.append((done, total)))
    assert (again.ran, again.skipped) == (0, 8)
    assert seen[-1] == (8, 8)


def test_learning_is_redone_when_its_table_is_gone(tmp_path, config):
    tasks = plan(config, SweepOptions(results=tmp_path, seeds=1, study="thesis", **SMALL))
    execute_plan(tasks, jobs=1)
    execution = [s for t in tasks for s in t if s.phase == "execution"][0]
    execution.store.unlink()
    (execution.folder / "run.json").unlink()
    summary = execute_plan(tasks, jobs=1)
    assert summary.ran == 1 + len(SMALL["strides"])  # that execution + its task's learning runs
    assert execution.complete()


def test_parallel_workers_write_the_same_records(tmp_path, config):
    serial = plan(config, SweepOptions(results=tmp_path / "a", seeds=1, study="thesis", **SMALL))
    parallel = plan(config, SweepOptions(results=tmp_path / "b", seeds=1, study="thesis", **SMALL))
    execute_plan(serial, jobs=1)
    assert execute_plan(parallel, jobs=2).ran == 8
    for ta, tb in zip(serial, parallel):
        for a, b in zip(ta, tb):
            pd.testing.assert_frame_equal(
                _records(a.folder)[EPISODES_CSV], _records(b.folder)[EPISODES_CSV]
            )


def test_bad_options_are_sweep_errors(config):
    with pytest.raises(SweepError, match="--workbooks must be one of"):
        plan(config, SweepOptions(workbooks="some"))
    with pytest.raises(SweepError, match="unknown study"):
        plan(config, SweepOptions(study="other"))
    with pytest.raises(SweepError, match="--engine must be one of"):
        execute_plan([], engine="dask")


def test_ray_engine_without_ray_is_one_line(cli, tmp_path):
    try:
        import ray  # noqa: F401

        pytest.skip("ray is installed")
    except ImportError:
        pass
    code, out, err = cli("reproduce", "--engine", "ray", "--results", tmp_path, "-q")
    assert code == 2
    assert err.strip() == (
        "biped: error: --engine ray needs Ray; install it with `pip install 'biped[cluster]'`"
    )


def test_cli_refuses_a_bad_workbooks_choice(cli, tmp_path):
    code, _, err = cli("reproduce", "--workbooks", "some", "--results", tmp_path, "-q")
    assert code == 2 and err.count("\n") == 1 and "--workbooks must be one of" in err


def test_cli_reproduce_runs_then_skips(cli, tmp_path):
    args = (
        "reproduce",
        "--study",
        "forgetting",
        "--forgetting-seeds",
        "2",
        "--workbooks",
        "none",
        "--jobs",
        "1",
        "--no-report",
        "--results",
        tmp_path,
    )
    code, out, err = cli(*args)
    assert code == 0, err
    # stderr is no terminal here: plain progress lines, no bar
    assert err and all(line.startswith(("biped: runs ", "biped: report "))
                       for line in err.splitlines()), err
    assert "18 runs: 18 ran, 0 already complete" in out
    assert len(_complete(tmp_path)) == 18
    code, out, _ = cli(*args)
    assert code == 0 and "18 runs: 0 ran, 18 already complete" in out
