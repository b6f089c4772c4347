"""The command line: good runs, and one-line errors with non-zero exits for bad input."""

import json
import os

import pytest
from conftest import ROOT

from biped_cli.outputs import plots


def only_folder(results):
    runs = [p for p in results.iterdir() if p.is_dir()]
    assert len(runs) == 1
    return runs[0]


def test_learn_then_execute(cli, tmp_path):
    res = tmp_path / "res"
    code, out, err = cli(
        "learn", "--joint", "hip", "--strides", "25", "--results", res, "-q", "--backend", "grid"
    )
    assert (code, err) == (0, "")
    run = only_folder(res)
    names = {p.name for p in run.iterdir()}
    assert {
        "Intermediate_HIP_learning_25.xlsx",
        "Final_HIP_learning_25.xlsx",
        "Graph_HIP_learning_25.xlsx",
        "iterations.png",
        "random_reward.png",
        "total_time.png",
        "steps.csv",
        "episodes.csv",
        "q_tables.csv",
        "config.yaml",
        "command.txt",
        "run.json",
    } <= names
    meta = json.loads((run / "run.json").read_text())
    assert meta["status"] == "complete" and meta["seed"] == 0 and meta["strides"] == 25
    assert "numpy" in meta["versions"]
    assert (res / "lookup.sqlite").exists()
    code, out, err = cli(
        "execute", "--joint", "hip", "--strides", "10", "--results", res, "--backend", "grid"
    )
    assert code == 0, err
    assert "hip execution" in out
    ex = [p for p in res.iterdir() if p.name.startswith("hip-execution-10")]
    assert len(ex) == 1 and (ex[0] / "Final_HIP_execution_10.xlsx").exists()


def test_runs_with_different_settings_never_collide(cli, tmp_path):
    res = tmp_path / "res"
    for extra in (
        [],
        ["--seed", "1"],
        ["--strides", "3"],
        ["--joint", "knee"],
        ["--config", ROOT / "configs" / "case1.yaml"],
    ):
        args = [
            "learn",
            "--joint",
            "hip",
            "--strides",
            "2",
            "--results",
            res,
            "-q",
            "--backend",
            "grid",
            *extra,
        ]
        assert cli(*args)[0] == 0
    assert len([p for p in res.iterdir() if p.is_dir()]) == 5


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["learn", "--joint", "elbow"], "unknown joint 'elbow'"),
        (["learn", "--joint", "hip", "--strides", "0"], "--strides"),
        (["learn", "--joint", "hip", "--strides", "-3"], "--strides"),
        (["learn", "--joint", "hip", "--strides", "2.5"], "--strides"),
        (["learn", "--joint", "hip", "--strides", "many"], "--strides"),
        (["learn", "--joint", "hip", "--seed", "-1"], "--seed"),
        (["learn", "--joint", "hip", "--backend", "gpu"], "run.backend"),
        (["learn", "--joint", "hip", "--config", "/no/such.yaml"], "does not exist"),
        (["learn", "--strides", "5"], "--joint"),
        (["learn", "--joint", "hip", "--bogus"], "--bogus"),
    ],
)
def test_bad_input_is_one_line(cli, tmp_path, args, needle):
    code, out, err = cli(*args, "--results", tmp_path / "res")
    assert code != 0
    assert needle in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "res").exists() or not any((tmp_path / "res").iterdir())


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("agent: {alpha: 2}\n", "agent.alpha"),
        ("agent: [\n", "not valid YAML"),
        ("joints: {hip: {states: 1}}\n", "states must be in 2..10000"),
        ("speed: 3\n", "unknown key"),
    ],
)
def test_bad_config_file(cli, tmp_path, text, needle):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    code, _, err = cli("learn", "--joint", "hip", "--config", p, "--results", tmp_path / "r")
    assert code == 2 and needle in err and err.count("\n") == 1


def test_unwritable_results(cli, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = cli("learn", "--joint", "hip", "--results", blocker / "sub", "--backend", "grid")
    assert code == 4 and "cannot write results directory" in err and err.count("\n") == 1


def test_execute_without_table_names_the_learn_command(cli, tmp_path):
    code, _, err = cli(
        "execute",
        "--joint",
        "knee",
        "--strides",
        "5",
        "--results",
        tmp_path / "r",
        "--backend",
        "grid",
    )
    assert code == 3
    assert "biped learn --joint knee --strides 5" in err and err.count("\n") == 1


def test_corrupt_store_is_refused_and_kept(cli, tmp_path):
    store = tmp_path / "bad.sqlite"
    store.write_bytes(b"\x00garbage" * 64)
    code, _, err = cli(
        "learn",
        "--joint",
        "hip",
        "--strides",
        "2",
        "--results",
        tmp_path / "r",
        "--store",
        store,
        "--backend",
        "grid",
        "-q",
    )
    assert code == 3 and "not a biped lookup store" in err
    assert store.read_bytes() == b"\x00garbage" * 64
    results = tmp_path / "r"
    assert not results.exists() or not any(p.is_dir() for p in results.iterdir())


def test_interrupt_leaves_no_partial_outputs(cli, tmp_path, monkeypatch):
    res = tmp_path / "r"
    assert (
        cli(
            "learn", "--joint", "hip", "--strides", "3", "--results", res, "-q", "--backend", "grid"
        )[0]
        == 0
    )
    before = {p.name: p.stat().st_mtime_ns for p in only_folder(res).iterdir()}
    store_before = (res / "lookup.sqlite").read_bytes()

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(plots, "write_plots", interrupted)  # imported by the run when it writes
    code, _, err = cli(
        "learn", "--joint", "hip", "--strides", "3", "--results", res, "-q", "--backend", "grid"
    )
    assert code == 130 and "interrupted" in err
    run = only_folder(res)  # the earlier complete run is untouched, no temp folder is left
    assert {p.name: p.stat().st_mtime_ns for p in run.iterdir()} == before
    assert [p.name for p in res.iterdir() if p.name.startswith(".")] == []
    assert (res / "lookup.sqlite").read_bytes() == store_before


def test_help_mentions_units_and_defaults(cli):
    code, out, _ = cli("learn", "--help")
    assert code == 0
    assert "strides" in out and "200" in out and "thesis" in out


def test_outputs_are_readable_files(cli, tmp_path):
    res = tmp_path / "r"
    cli("learn", "--joint", "ankle", "--strides", "2", "--results", res, "-q", "--backend", "grid")
    for p in only_folder(res).iterdir():
        assert os.stat(p).st_mode & 0o044, p  # not left with mkstemp's 0600


def test_real_ctrl_c_during_a_physics_run_leaves_nothing(tmp_path):
    """SIGINT to a real `biped learn` process: exit 130, no run folder, no temp folder, no store."""
    import signal
    import subprocess
    import sys
    import time

    res = tmp_path / "r"
    proc = subprocess.Popen(
        [sys.executable, "-m", "biped_cli", "learn", "--joint", "hip", "--strides", "200",
         "--backend", "pybullet", "--results", str(res), "-q"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # a suite started in the background (sh -c '... &') ignores SIGINT, and so would the
        # child: give it the terminal's default, as a user's shell does
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    # imports done (4 s was too short at load 15), the physics loop running: the run takes
    # 28-34 s on a quiet machine and writes nothing into res until its end
    time.sleep(10.0)
    assert proc.poll() is None, "the run ended before the interrupt; the test needs a longer run"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.strip() == "biped: interrupted; no partial outputs were kept"
    assert list(res.iterdir()) == []  # the probe-checked folder exists, and nothing is in it


def test_missing_urdf_is_one_line(cli, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(f"physics: {{urdf: {tmp_path / 'nope.urdf'}}}\n")
    code, _, err = cli("learn", "--joint", "hip", "--strides", "2", "--config", cfg,
                       "--results", tmp_path / "r", "--backend", "pybullet")
    assert code == 5 and "nope.urdf" in err and err.count("\n") == 1


def test_joint_the_urdf_lacks_is_one_line(cli, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("joints: {hip: {urdf_joint: hip_twist}}\n")
    code, _, err = cli("learn", "--joint", "hip", "--strides", "2", "--config", cfg,
                       "--results", tmp_path / "r", "--backend", "pybullet")
    assert code == 5 and "left_hip_twist" in err and err.count("\n") == 1


def test_gait_command_writes_the_plot(cli, tmp_path):
    code, out, _ = cli("gait", "--out", tmp_path / "g" / "gait.png")
    assert code == 0 and "gait.png" in out
    assert (tmp_path / "g" / "gait.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
