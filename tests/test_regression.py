"""CI regression: a small deterministic grid sweep held to tests/baseline.json."""

import json

import pytest
from conftest import ROOT

from biped_cli.config import resolve
from biped_cli.studies import regression

BASELINE = ROOT / "tests" / "baseline.json"


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    return regression.summarize(regression.run_sweep(tmp_path_factory.mktemp("regression")))


@pytest.fixture(scope="module")
def baseline():
    return json.loads(BASELINE.read_text())


def test_baseline_states_its_tolerances(baseline):
    metrics = {m for cell in baseline["cells"].values() for m in cell}
    assert metrics <= set(baseline["tolerances"])
    joints = resolve(None).joints
    assert len(baseline["cells"]) == len(joints) * len(regression.STRIDES)


def test_sweep_matches_the_baseline(summary, baseline):
    moved = regression.check(summary, baseline)
    assert not moved, "regression sweep moved beyond the baseline:\n" + regression.table(moved)


@pytest.mark.parametrize("metric", sorted(regression.TOLERANCES))
def test_check_fails_when_a_metric_leaves_its_tolerance(summary, baseline, metric):
    tol = baseline["tolerances"][metric]
    pushed = json.loads(json.dumps(summary))
    pushed["knee/50"][metric] += tol + 1.0
    moved = regression.check(pushed, baseline)
    assert [(m.cell, m.metric) for m in moved] == [("knee/50", metric)]
    text = regression.table(moved)
    assert "knee/50" in text and metric in text and "baseline" in text.splitlines()[0]


def test_check_passes_inside_the_tolerance(summary, baseline):
    nudged = json.loads(json.dumps(summary))
    nudged["hip/25"]["mean_later_iterations"] += baseline["tolerances"]["mean_later_iterations"] / 2
    assert regression.check(nudged, baseline) == []


def test_a_missing_cell_is_a_regression(summary, baseline):
    partial = {k: v for k, v in summary.items() if k != "ankle/25"}
    moved = regression.check(partial, baseline)
    assert {m.cell for m in moved} == {"ankle/25"}
    assert "missing" in regression.table(moved)
