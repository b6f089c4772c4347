"""The forgetting study's part of the report: measures per run, tests, and a plain statement."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped_cli.experiments.forgetting import (
    MEASURES,
    SCENARIO_NOTES,
    Comparison,
    compare_variants,
    run_measures,
)
from biped_cli.report.data import ResultSet
from biped_cli.report.doc import Block, Figure, Heading, Para, Table
from biped_cli.report.fmt import fmt


@dataclass(frozen=True)
class StudyResult:
    """The study as measured: values per (measure, variant, scenario), non-converged, tests."""

    measures: dict[tuple[str, str, str], list[float]]
    censored: dict[tuple[str, str], int]
    tests: list[Comparison]


def forgetting_result(rs: ResultSet) -> StudyResult:
    """Both measures of every forgetting run, and the pairwise tests."""
    d = rs.design
    n_states = rs.config.joints[d.joint].states
    measures: dict[tuple[str, str, str], list[float]] = {}
    censored: dict[tuple[str, str], int] = {}
    for v in d.variants:
        for s in d.scenarios:
            m = rs.matrix(d.joint, "learning", d.episodes, "iterations", v, s)
            got = [run_measures(row, n_states, s, d) for row in m]
            if not got:
                continue
            for name in MEASURES:
                measures[(name, v, s)] = [values[name] for values, _ in got]
            censored[(v, s)] = sum(not ok for _, ok in got)
    return StudyResult(measures, censored, compare_variants(measures, d))


def _method(rs: ResultSet, res: StudyResult) -> Para:
    d = rs.design
    n = min(len(v) for v in res.measures.values())
    n_states = rs.config.joints[d.joint].states
    scenarios = "; ".join(design_line(d, sc, n_states) for sc in d.scenarios)
    return Para(
        f"Variants `thesis` (epsilon reset each episode, decayed per step), `standard` "
        f"(constant epsilon, random ties) and `value-decay` "
        f"(Q <- {rs.config.agent.value_decay} x Q between episodes); {d.joint}, "
        f"{d.episodes} learning episodes, {n} seeds per cell or more. Scenarios: {scenarios}. "
        f"Measures, counted from episode 1 (static) or from the goal's move: (1) episodes to "
        f"converge, where converged = the first of {d.window} consecutive episodes that each "
        f"take at most the fewest possible iterations + {d.slack} "
        f"({n_states - 2 + d.slack} for the last grid state as goal, "
        f"{d.middle_goal - 2 + d.slack} for the middle one); runs that never converge count "
        f"as the episodes left + 1; (2) mean iterations of the first {d.window} episodes (what "
        f"a new or changed task costs at once: the cost of outdated knowledge); (3) mean "
        f"iterations per episode. Test: two-sided "
        f"Mann-Whitney U for every pair of variants, per scenario and measure, Holm-corrected "
        f"over all {len(res.tests)} tests, significant at {d.alpha}."
    )


def design_line(d, scenario: str, n_states: int) -> str:
    """One scenario in words, with what makes it a test of forgetting."""
    note = SCENARIO_NOTES.get(scenario)
    return d.title(scenario, n_states) + (f" ({note})" if note else "")


def _cells(rs: ResultSet, res: StudyResult) -> Table:
    body = []
    for s in rs.design.scenarios:
        for v in rs.design.variants:
            if ("converge", v, s) not in res.measures:
                continue
            row = [s, v, str(len(res.measures[("converge", v, s)]))]
            for name in MEASURES:
                vals = res.measures[(name, v, s)]
                q1, q3 = np.percentile(vals, [25, 75])
                row += [fmt(float(np.median(vals))), f"{fmt(float(q1))}–{fmt(float(q3))}"]
            row.append(str(res.censored[(v, s)]))
            body.append(tuple(row))
    header = ("Scenario", "Variant", "Seeds")
    for label in MEASURES.values():
        header += (f"{label}: median", "IQR")
    return Table(header + ("Never converged",), tuple(body))


def _tests(res: StudyResult) -> Table:
    body = tuple(
        (
            MEASURES[t.measure],
            t.scenario,
            f"{t.a} vs {t.b}",
            fmt(t.median_a),
            fmt(t.median_b),
            f"{t.u:.1f}",
            f"{t.p:.3g}",
            f"{t.p_holm:.3g}",
            "yes" if t.significant else "no",
        )
        for t in res.tests
    )
    header = (
        "Measure",
        "Scenario",
        "Pair",
        "Median A",
        "Median B",
        "U",
        "p",
        "p (Holm)",
        "Significant",
    )
    return Table(header, body)


def statement(res: StudyResult) -> str:
    """The study's result in plain words: which differences are significant, which way."""
    if not res.tests:
        return "Too few runs per cell for a test."
    parts = []
    for t in (t for t in res.tests if t.significant):
        lower = t.a if t.median_a < t.median_b else t.b
        parts.append(
            f"{MEASURES[t.measure]}, {t.scenario}: {t.a} vs {t.b} (p_Holm = {t.p_holm:.2g}; "
            f"lower for {lower})"
        )
    rest = [
        f"{MEASURES[t.measure]}, {t.scenario}: {t.a} vs {t.b}"
        for t in res.tests
        if not t.significant
    ]
    text = "Significant differences: " + ("; ".join(parts) if parts else "none") + "."
    if rest:
        text += " Not significant: " + "; ".join(rest) + "."
    return text


def forgetting_blocks(rs: ResultSet, res: StudyResult, fig: Figure | None) -> list[Block]:
    """The report section of the forgetting study."""
    blocks: list[Block] = [Heading("Beyond the thesis: does forgetting help?")]
    if not res.measures:
        return blocks + [
            Para("No forgetting-study runs found (run `biped reproduce --study forgetting`).")
        ]
    blocks.append(_method(rs, res))
    if fig is not None:
        blocks.append(fig)
    blocks += [_cells(rs, res), _tests(res), Para(statement(res))]
    return blocks
