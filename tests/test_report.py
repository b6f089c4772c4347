"""`biped report`: built from a tiny results folder written by the real sweep code."""

import re

import numpy as np
import pytest
from matplotlib.image import imread
from openpyxl import load_workbook

from biped_cli.config import resolve
from biped_cli.experiments.forgetting import (
    StudyDesign,
    episodes_to_converge,
    holm,
    run_measures,
    study_config,
)
from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.single import simulate
from biped_cli.experiments.sweep import SweepOptions, plan
from biped_cli.outputs.workbooks import final_headers
from biped_cli.report.build import REPORT_HTML, REPORT_MD, SUMMARY_XLSX, NoRunsError, build_report
from biped_cli.report.compare import printed_precision, thesis_values
from biped_cli.report.data import bootstrap_band

PNG = b"\x89PNG\r\n\x1a\n"
FIGURES = (
    ["fig_9_13_hip_iterations", "fig_9_14_knee_iterations", "fig_9_15_ankle_iterations"]
    + [
        f"fig_9_{n}_{j}_{p}_time"
        for n, (j, p) in zip(
            range(16, 22),
            [(j, p) for j in ("hip", "knee", "ankle") for p in ("learning", "execution")],
        )
    ]
    + ["fig_9_22_random_values"]
    + [
        f"fig_9_{n}_{j}_{p}_reward"
        for n, (j, p) in zip(
            range(23, 29),
            [(j, p) for j in ("hip", "knee", "ankle") for p in ("learning", "execution")],
        )
    ]
    + [
        "fig_9_29_combined_iterations",
        "fig_9_30_combined_total_time_s",
        "fig_forgetting_learning_curves",
    ]
)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Two seeds of the grid at 25 and 200 strides, three of the forgetting study; the report,
    and the progress calls it made while it was written."""
    results = tmp_path_factory.mktemp("results")
    config = resolve(None, {"run": {"backend": "grid"}})
    opts = SweepOptions(
        results=results, seeds=2, forgetting_seeds=3, strides=(25, 200), workbooks="none", jobs=1
    )
    execute_plan(plan(config, opts), jobs=1)
    calls = []
    outcome = build_report(results, results / "report", config,
                           progress=lambda d, n: calls.append((d, n)))
    return outcome, calls


@pytest.fixture(scope="module")
def report(built):
    return built[0]


def test_every_figure_is_a_valid_png(report):
    for name in FIGURES:
        path = report.out / "figures" / f"{name}.png"
        assert path.read_bytes()[:8] == PNG, name
        image = imread(path)
        assert image.shape[0] > 100 and image.shape[1] > 100
    assert report.figures == len(FIGURES)


def test_summary_workbook_has_the_thesis_layouts(report):
    wb = load_workbook(report.out / SUMMARY_XLSX, read_only=True)
    for table in ("9.7", "9.8", "9.9", "9.10", "9.11", "9.12"):
        rows = list(wb[f"Table {table}"].iter_rows(values_only=True))
        assert list(rows[0]) == final_headers(21, 2)
        assert isinstance(rows[1][0], (int, float)) and rows[1][0] >= 19  # iterations
        assert len(rows) == 1 + 21  # headers, then Q and C down the 21 states
        assert all(r[4] is not None and r[6] == max(r[4], r[5]) for r in rows[1:])
    rows = list(wb["Table 9.13"].iter_rows(values_only=True))
    assert rows[0] == ("HIP JOINT", None, "KNEE JOINT", None, "ANKLE JOINT", None)
    assert rows[1] == ("Episodes", "Iterations") * 3
    assert [r[0] for r in rows[2:]] == list(range(1, 25))
    comparison = list(wb["Comparison"].iter_rows(values_only=True))
    assert len(comparison) == 1 + len(thesis_values())


def test_html_is_self_contained(report):
    html = (report.out / REPORT_HTML).read_text()
    assert "http://" not in html and "https://" not in html
    assert "<link" not in html and "@import" not in html and "url(" not in html
    sources = re.findall(r"""src\s*=\s*["']?([^"' >]+)""", html)
    assert len(sources) == len(FIGURES)
    assert all(s.startswith("data:image/png;base64,") for s in sources)


def test_markdown_lists_every_thesis_value(report):
    md = (report.out / REPORT_MD).read_text()
    for v in thesis_values():
        assert f"| {v['source']} | {v['what']} |" in md
    for name in FIGURES:
        assert f"(figures/{name}.png)" in md


def test_converged_hip_q_value_holds(report):
    """Table 9.10's Q(20,1) = 3.715767 is what every seed converges to (test_runner too)."""
    md = (report.out / REPORT_MD).read_text()
    row = next(line for line in md.splitlines() if "hip episode 200, Q(20,1)" in line)
    assert row.rstrip().endswith("| yes |")


def test_report_on_an_empty_folder_is_one_line(cli, tmp_path):
    code, _, err = cli("report", "--results", tmp_path, "--out", tmp_path / "r")
    assert code == 2 and err.startswith("biped: error: no complete runs") and err.count("\n") == 1
    with pytest.raises(NoRunsError):
        build_report(tmp_path, None, resolve(None))
    code, _, err = cli("report", "--results", tmp_path / "missing")
    assert code == 2 and "does not exist" in err and err.count("\n") == 1


def test_thesis_values_carry_their_sources():
    values = thesis_values()
    assert sum(v["source"] == "Table 9.13" for v in values) == 72
    for v in values:
        assert v["source"] and v["what"]
        assert ("value" in v) != ("range" in v)


def test_printed_precision():
    assert printed_precision(3.715767) == pytest.approx(5e-7)
    assert printed_precision(21) == 0.0
    assert printed_precision(0.00615) == pytest.approx(5e-6)


def test_bootstrap_band_brackets_the_median():
    rng = np.random.default_rng(1)
    values = rng.normal(10, 1, size=(40, 3))
    b = bootstrap_band(values)
    assert np.all(b.low <= b.median) and np.all(b.median <= b.high)
    assert np.all(b.high - b.low < 1.5)  # the median of 40 draws is known to about +-0.5
    one = bootstrap_band(values[:1])
    assert np.array_equal(one.low, one.high)


def test_convergence_by_hand():
    it = np.array([45, 30, 25, 24, 23, 26, 25, 25, 25, 25, 25, 21])
    # bound 19 + 6 = 25: episodes 7-11 are the first five in a row within it
    assert episodes_to_converge(it, 19, 5, 6) == 7
    assert episodes_to_converge(it[:9], 19, 5, 6) is None


def test_holm_by_hand():
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])


def test_study_design_defaults_match_the_docs():
    d = StudyDesign()
    assert d.goals("static", 21) == (None, None)
    assert d.goals("goal-nearer", 21) == (None, (101, 11))
    assert d.goals("goal-farther", 21) == (11, (101, 21))
    with pytest.raises(ValueError, match="unknown scenario"):
        d.goals("dynamic", 21)


def test_study_config_sets_the_goals_and_keeps_execution_below_the_final_goal():
    d = StudyDesign()
    near = study_config(resolve(None), d, "standard", "goal-nearer")
    assert near.task.goal_shift == (101, 11) and near.task.execution_start == (1, 10)
    assert near.agent.variant == "standard" and near.run.backend == "grid"
    far = study_config(resolve(None), d, "thesis", "goal-farther")
    assert far.task.goal == 11 and far.task.goal_shift == (101, 21)
    assert far.task.execution_start == (1, 18)


def test_goal_farther_learns_the_middle_goal_first_then_the_last(tmp_path):
    cfg = study_config(resolve(None), StudyDesign(shift_episode=4), "thesis", "goal-farther")
    rec, _, _ = simulate(cfg, "hip", "learning", 6)
    goals = rec.steps.groupby("episode")["goal"].first().tolist()
    assert goals == [10, 10, 10, 20, 20, 20]  # 0-based: state 11, then state 21
    assert rec.episodes["reached_goal"].all()


def test_run_measures_count_from_the_shift():
    d = StudyDesign(episodes=12, shift_episode=6, middle_goal=11)
    static = np.array([40, 30, 25, 25, 25, 25, 25, 10, 9, 9, 9, 9])
    values, converged = run_measures(static, 21, "static", d)
    assert converged and values["converge"] == 3 and values["mean"] == pytest.approx(static.mean())
    # goal-nearer: from episode 6 on the bound is 9 + 6 = 15; episodes 7-11 are the first window
    nearer = np.array([40, 30, 25, 25, 25, 25, 15, 15, 9, 9, 9, 30])
    values, converged = run_measures(nearer, 21, "goal-nearer", d)
    assert converged and values["converge"] == 2
    assert values["mean"] == pytest.approx(nearer[5:].mean())
    assert values["early"] == pytest.approx(nearer[5:10].mean())
    # goal-farther: from episode 6 on the bound is 19 + 6 = 25; never five in a row here
    farther = np.array([12, 10, 9, 9, 9, 40, 30, 25, 25, 26, 25, 25])
    values, converged = run_measures(farther, 21, "goal-farther", d)
    assert not converged and values["converge"] == 8


def test_forgetting_tests_cover_every_pair_scenario_and_measure(report):
    wb = load_workbook(report.out / SUMMARY_XLSX, read_only=True)
    rows = list(wb["Forgetting tests"].iter_rows(values_only=True))
    assert rows[0][:3] == ("Measure", "Scenario", "Variant A")
    assert len(rows) == 1 + 3 * 3 * 3  # measures x scenarios x pairs of 3 variants
    assert all(0 <= r[7] <= r[8] <= 1 for r in rows[1:])  # p <= Holm-adjusted p
    md = (report.out / REPORT_MD).read_text()
    assert "Significant differences:" in md and "Mann-Whitney" in md


def test_report_reports_its_progress(built):
    """``progress(done, total)`` from 0 to total, a step at a time, as the report is written."""
    _, calls = built
    total = calls[0][1]
    assert [d for d, _ in calls] == list(range(total + 1))
    assert {n for _, n in calls} == {total}
