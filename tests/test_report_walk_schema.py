"""`biped report` never trusts a walk's run.json: each is checked against the record's schema
(types, ranges, the outcome's agreement with its gap and band) and skipped with one warning
line, counted in the report; a stray results/run.json hides no run.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from biped_cli.locomotion import protocol
from biped_cli.report import walk_record
from biped_cli.report.data import scan
from biped_cli.report.walk import load_walks

#: a walk's run.json as `biped walk` writes it (the keys the report reads)
GOOD = {
    "seed": 0, "outcome": "reached", "trajectory": "tables", "guide": "sagittal",
    "ball_xy_m": [1.5, 0.0], "phase": "execution", "stop_band_m": [0.05, 0.3],
    "stop_gap_m": 0.17, "falls": 0, "steps": 6, "fall_reason": None,
    "distance_walked_m": 0.9, "ball_moved_m": 0.0, "ball_touched": False,
    "end_speed_mps": 0.0, "relocalized": 2,
    "looks": [{"t_s": 1.0, "expected_in_view": True, "found": True, "ball_x_est_m": 1.5}] * 2,
    "speed_mps": 0.2, "tracking_rms_deg": 2.0, "reference_jerk_deg_s3": 400.0,
}

#: name -> (changes to GOOD, or raw JSON text) a tampered record
TAMPERED = {
    "seed-a-list": {"seed": [1, 2]},
    "seed-true": {"seed": True},
    "found-a-string": {"looks": [{"found": "yes"}]},
    "no-ball-never-walked": {"steps": 0, "outcome": "unreachable", "ball_xy_m": None},
    "reached-far-off": {"stop_gap_m": 2.5},
    "band-huge": {"stop_band_m": [-100, 100], "stop_gap_m": 50.0},
    "band-reversed": {"stop_band_m": [0.3, 0.05]},
    "teleported": {"outcome": "teleported"},
    "speed-inf": "speed_mps",
    "steps-true": {"steps": True},
    "huge-integer": "stop_gap_m",
    "missed-in-band": {"outcome": "missed"},
    "reached-pushed": {"ball_moved_m": 0.5},
    "falls-text": {"falls": "none"},
    "ball-far-away": {"ball_xy_m": [1e250, 0.0]},
}


def _text(change) -> str:
    if isinstance(change, dict):
        return json.dumps({**GOOD, **change})
    if change == "speed_mps":  # Python's JSON reads Infinity
        return json.dumps({**GOOD, "speed_mps": float("inf")})
    return json.dumps(GOOD).replace('"stop_gap_m": 0.17', '"stop_gap_m": 1' + "0" * 400)


def _walk(results: Path, name: str, text: str) -> Path:
    folder = results / f"walk-tables-sagittal-{name}"
    folder.mkdir(parents=True)
    (folder / "run.json").write_text(text)
    return folder


def test_the_good_record_is_usable_and_every_tampering_is_named():
    assert walk_record.problem(dict(GOOD)) is None
    for name, change in TAMPERED.items():
        why = walk_record.problem(json.loads(_text(change)))
        assert why, name


def test_the_reports_pushed_threshold_is_the_walks():
    assert walk_record.MOVED_M == protocol.MOVED_M


def test_tampered_walks_are_skipped_one_line_each_and_counted(tmp_path, cli):
    results = tmp_path / "results"
    _walk(results, "good", json.dumps(GOOD))
    for name, change in TAMPERED.items():
        _walk(results, name, _text(change))
    (results / "run.json").write_text("{stray")  # hides nothing
    code, out, err = cli("report", "--results", results, "-q")
    assert code == 0, err
    assert "Traceback" not in err and "Traceback" not in out
    lines = err.splitlines()
    for name in TAMPERED:
        assert sum(f"walk-tables-sagittal-{name}:" in line and "skipped damaged run folder"
                   in line for line in lines) == 1, (name, err)
    md = (results / "report" / "report.md").read_text()
    assert "1 walks: 1 ball positions" in md
    skipped = len(lines)
    assert skipped >= len(TAMPERED)
    assert f"{skipped} damaged run folder(s) were skipped" in md
    assert "teleported" not in md and "inf" not in md.split("skipped")[0]


@pytest.mark.parametrize("name", ["reached-far-off", "band-huge", "speed-inf", "huge-integer"])
def test_impossible_values_are_never_shown_as_measured(tmp_path, name):
    results = tmp_path / "results"
    _walk(results, name, _text(TAMPERED[name]))
    damaged: list = []
    assert load_walks(results, damaged) == []
    assert len(damaged) == 1 and name in str(damaged[0][0])


def test_a_stray_run_json_at_the_top_hides_no_run(tmp_path, cli):
    results = tmp_path / "results"
    code, _, err = cli("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q",
                       "--results", results, "--store", tmp_path / "s.sqlite")
    assert code == 0, err
    _walk(results, "good", json.dumps(GOOD))
    (results / "run.json").write_text(json.dumps({"status": "complete"}))
    runs, _, _ = scan(results)
    assert len(runs) == 1
    assert len(load_walks(results)) == 1


@pytest.mark.parametrize(("key", "value"), [("seed", 10**400), ("seed", -1),
                                            ("strides", 10**7)])
def test_a_learning_records_numbers_are_held_to_their_ranges(tmp_path, cli, key, value):
    results = tmp_path / "results"
    code, _, err = cli("learn", "--joint", "hip", "--strides", "3", "--backend", "grid", "-q",
                       "--results", results, "--store", tmp_path / "s.sqlite")
    assert code == 0, err
    (run_json,) = results.glob("*/run.json")
    info = json.loads(run_json.read_text())
    run_json.write_text(json.dumps({**info, key: value}))
    runs, _, damaged = scan(results)
    assert runs == [] and len(damaged) == 1 and "out of range" in damaged[0][1]
