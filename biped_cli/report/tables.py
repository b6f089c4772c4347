"""The thesis's tables 9.7-9.13, regenerated: a summary workbook (openpyxl) and report tables.

Tables 9.7-9.12 (final data of episodes 1 and 200 per joint) are one run's, as in the thesis:
the first seed's 200-stride learning run, laid out as a Final-workbook sheet (digest §5).
Table 9.13 (iterations in episodes 1-24) is the median over seeds, with its band beside it on a
second sheet. The comparison with the thesis and the forgetting study's tests get a sheet each.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from openpyxl import Workbook

from biped_cli.atomic import atomic_path
from biped_cli.experiments.forgetting import Comparison
from biped_cli.outputs.workbooks import final_headers
from biped_cli.report.compare import LEARNING_STRIDES, Row
from biped_cli.report.data import ResultSet, bootstrap_band
from biped_cli.report.doc import Table
from biped_cli.report.fmt import fmt

FINAL_TABLES = {  # thesis table number -> (joint, episode)
    "9.7": ("hip", 1),
    "9.8": ("knee", 1),
    "9.9": ("ankle", 1),
    "9.10": ("hip", 200),
    "9.11": ("knee", 200),
    "9.12": ("ankle", 200),
}
T913_EPISODES = 24
COMPARISON_HEADER = (
    "Source",
    "Value",
    "Thesis",
    "Ours: median",
    "95 % CI of median",
    "95 % of seeds",
    "Seeds",
    "Thesis inside?",
)


@dataclass(frozen=True)
class FinalData:
    """One episode of one run: its figures, Q table and greedy actions (Final-sheet layout)."""

    table: str
    joint: str
    episode: int
    seed: int
    figures: tuple[float, float, float, float]  # iterations, mean random, reward, time (s)
    q: np.ndarray  # (states, actions)
    actions: tuple[int, ...]  # greedy action value per state


def final_data(rs: ResultSet) -> list[FinalData]:
    """Tables 9.7-9.12 from the first seed's 200-stride learning runs (where present)."""
    out = []
    values = np.asarray(rs.config.task.actions)
    for table, (joint, episode) in FINAL_TABLES.items():
        runs = rs.select(joint, "learning", LEARNING_STRIDES)
        if not runs:
            continue
        # the first seed whose Q table is intact (q_of drops a damaged run from the set)
        found = next(((r, q) for r in runs if (q := rs.q_of(r)) is not None), None)
        if found is None:
            continue
        run, q_all = found
        ep = rs.episodes_of(run).set_index("episode").loc[episode]
        q = q_all[episode - 1]
        figures = (
            float(ep["iterations"]),
            float(ep["mean_random"]),
            float(ep["total_reward"]),
            float(ep["total_time_s"]),
        )
        greedy = tuple(int(a) for a in values[np.argmax(q, axis=1)])
        out.append(FinalData(table, joint, episode, run.seed, figures, q, greedy))
    return out


def table_913(rs: ResultSet) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, int]]:
    """Per joint: median, band low, band high of iterations in episodes 1-24, and seeds."""
    out = {}
    for joint in rs.config.joints:
        m = rs.matrix(joint, "learning", LEARNING_STRIDES, "iterations")[:, :T913_EPISODES]
        if len(m):
            b = bootstrap_band(m)
            out[joint] = (b.median, b.low, b.high, b.n)
    return out


def _final_sheet(ws, fd: FinalData) -> None:
    n_states, n_actions = fd.q.shape
    ws.append(final_headers(n_states, n_actions))
    best = fd.q.max(axis=1)
    for s in range(n_states):
        head = list(fd.figures) if s == 0 else [None] * 4
        tail = list(fd.actions) if s == 0 else []
        ws.append(head + [float(v) for v in fd.q[s]] + [float(best[s])] + tail)




# size: one sheet after the other, in the workbook's order
def write_workbook(
    path: Path,
    finals: list[FinalData],
    t913: dict,
    rows: list[Row],
    tests: list[Comparison],
    thesis_913: dict[str, list[int]],
) -> None:
    """summary.xlsx: Tables 9.7-9.13 in the thesis layouts, the comparison, the tests."""
    wb = Workbook()
    wb.remove(wb.active)
    for fd in finals:
        _final_sheet(wb.create_sheet(f"Table {fd.table}"), fd)
    ws = wb.create_sheet("Table 9.13")
    joints = list(t913)
    ws.append([c for j in joints for c in (f"{j.upper()} JOINT", None)])
    ws.append([c for _ in joints for c in ("Episodes", "Iterations")])
    for i in range(T913_EPISODES):
        ws.append([c for j in joints for c in (i + 1, _cell(t913[j][0], i))])
    ws = wb.create_sheet("Table 9.13 bands")
    ws.append(["Joint", "Episode", "Median", "Band low", "Band high", "Seeds", "Thesis"])
    for j in joints:
        med, lo, hi, n = t913[j]
        for i in range(len(med)):
            theirs = thesis_913.get(j, [])
            ws.append(
                [
                    j,
                    i + 1,
                    float(med[i]),
                    float(lo[i]),
                    float(hi[i]),
                    n,
                    theirs[i] if i < len(theirs) else None,
                ]
            )
    ws = wb.create_sheet("Comparison")
    ws.append(list(COMPARISON_HEADER))
    for r in rows:
        ws.append(
            [r.source, r.what, r.theirs, r.median, _pair(r.ci), _pair(r.band), r.n, r.verdict]
        )
    ws = wb.create_sheet("Forgetting tests")
    ws.append(
        [
            "Measure",
            "Scenario",
            "Variant A",
            "Variant B",
            "Median A",
            "Median B",
            "U",
            "p",
            "p (Holm)",
            "Significant",
        ]
    )
    for t in tests:
        ws.append(
            [
                t.measure,
                t.scenario,
                t.a,
                t.b,
                t.median_a,
                t.median_b,
                t.u,
                t.p,
                t.p_holm,
                "yes" if t.significant else "no",
            ]
        )
    with atomic_path(path) as tmp:
        wb.save(tmp)


def _cell(values: np.ndarray, i: int) -> float | None:
    return float(values[i]) if i < len(values) else None


def _pair(p: tuple[float, float] | None) -> str:
    return "" if p is None else f"{fmt(p[0])}–{fmt(p[1])}"


def comparison_table(rows: list[Row]) -> Table:
    """The comparison as a report table."""
    body = tuple(
        (r.source, r.what, r.theirs, fmt(r.median), _pair(r.ci), _pair(r.band), str(r.n), r.verdict)
        for r in rows
    )
    return Table(COMPARISON_HEADER, body)


def final_tables(finals: list[FinalData]) -> list[Table]:
    """Tables 9.7-9.12 as report tables: a row per state."""
    out = []
    for fd in finals:
        it, mr, rew, t = fd.figures
        best = fd.q.max(axis=1)
        header = ("State", *(f"Q(:,{a + 1})" for a in range(fd.q.shape[1])), "C", "Action")
        body = tuple(
            (str(s + 1), *(f"{v:.6g}" for v in fd.q[s]), f"{best[s]:.6g}", str(fd.actions[s]))
            for s in range(fd.q.shape[0])
        )
        caption = (
            f"Table {fd.table} (ours): {fd.joint} joint, final data episode {fd.episode} "
            f"(seed {fd.seed}) — iterations {fmt(it)}, mean random {mr:.5f}, "
            f"total reward {rew:.5g}, total time {t:.5f} s"
        )
        out.append(Table(header, body, caption))
    return out


def t913_table(t913: dict, thesis_913: dict[str, list[int]]) -> Table:
    """Table 9.13 as a report table: ours (median [band]) beside the thesis, per joint."""
    joints = list(t913)
    header = ("Episode", *(h for j in joints for h in (f"{j} ours", f"{j} thesis")))
    body = []
    for i in range(T913_EPISODES):
        row = [str(i + 1)]
        for j in joints:
            med, lo, hi, n = t913[j]
            ours = f"{fmt(med[i])} [{fmt(lo[i])}–{fmt(hi[i])}]" if i < len(med) else "–"
            theirs = thesis_913.get(j, [])
            row += [ours, str(theirs[i]) if i < len(theirs) else "–"]
        body.append(tuple(row))
    n = max((v[3] for v in t913.values()), default=0)
    return Table(
        header,
        tuple(body),
        f"Table 9.13: iterations in learning episodes 1-24 "
        f"(200-stride runs; ours: median of {n} seeds [95 % "
        "bootstrap band])",
    )
