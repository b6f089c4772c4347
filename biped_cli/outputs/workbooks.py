"""The thesis's three workbooks per run, rendered from the run records (digest §5, App. D).

* ``Intermediate_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode, a row per counted step.
* ``Final_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode: its figures, the Q table after it,
  the greedy action per state, and the start/action/next-state sequences below.
* ``Graph_<JOINT>_<phase>_<N>.xlsx`` — one sheet, a row per episode.

States are angles in degrees. The thesis's headers are kept exactly; the unit of each time
column is stated once, as a comment on its header cell (``UNIT_NOTES``, the README's units table),
and the plots of the same numbers use the same unit (``TIME_UNIT``). Every sheet has its columns
sized to their content and its header row frozen, so it prints and scrolls readably. The MATLAB
code leaks rows of longer earlier episodes into later sheets and once averages the wrong
variable; those slips are not reproduced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from openpyxl import Workbook
from openpyxl.cell import WriteOnlyCell
from openpyxl.comments import Comment
from openpyxl.utils import get_column_letter

from biped_cli.atomic import atomic_path
from biped_cli.learning.columns import PHYSICS_COLUMNS
from biped_cli.learning.records import RunRecords

INTERMEDIATE_HEADERS = (
    "Random Number", "Current Action", "Current State", "Next State",
    "Reward", "Epsilon", "Time", "Distance",
)  # fmt: skip
PHYSICS_HEADERS = {
    "commanded_deg": "Commanded Angle (deg)",
    "measured_deg": "Measured Angle (deg)",
    "zmp_x_m": "ZMP x (m)",
    "zmp_y_m": "ZMP y (m)",
    "margin_m": "Support Margin (m)",
    "stable": "Stable",
    "torque_nm": "Joint Torque (N m)",
    "sim_time_s": "Simulated Time (s)",
}
GRAPH_HEADERS = ("Episodes", "Iterations", "Mean Random", "Total Rewards", "Total Time")
START_LABEL, ACTION_LABEL, NEXT_LABEL = "Start State :", "Action Taken :", "Next State :"
TIME_UNIT = "s"  # the workbooks' time columns and every plot of them
UNIT_NOTES = {
    "Time": f"Unit: {TIME_UNIT}. Wall-clock time of our Python loop, cumulative within the "
    "episode (not MATLAB's).",
    "Total Time": f"Unit: {TIME_UNIT}. Wall-clock time of the episode's counted steps "
    "(our Python loop, not MATLAB's).",
}
WIDTH_MIN, WIDTH_MAX = 6, 40  # characters; long texts wrap no further than this


def final_headers(n_states: int, n_actions: int) -> list[str]:
    """Row 1 of a Final sheet: the thesis's headers, generalised to any grid and action set."""
    return (
        ["Iterations", "Mean Random", "Total Reward", "Total Time"]
        + [f"Q(:,{a + 1})" for a in range(n_actions)]
        + ["C"]
        + [f"Action {k + 1}" for k in range(n_states)]
    )


def sheet_name(episode: int) -> str:
    """The sheet holding ``episode`` (one sheet per episode, as the thesis writes them)."""
    return f"Episode {episode}"


def workbook_names(joint: str, phase: str, strides: int) -> dict[str, str]:
    """File names of the three workbooks, as the thesis names them."""
    tail = f"{joint.upper()}_{phase}_{strides}.xlsx"
    return {kind: f"{kind}_{tail}" for kind in ("Intermediate", "Final", "Graph")}


def _save(wb: Workbook, path: Path) -> None:
    with atomic_path(path) as tmp:
        wb.save(tmp)


def _num(v):
    """A cell value: numpy scalars as Python numbers, NaN as an empty cell."""
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and v != v:
        return None
    return v


def _floats(values) -> list:
    return [_num(v) for v in values]


def _text(v) -> str:
    """How wide a cell's value shows: floats as Excel's General format, ~10 digits."""
    if v is None:
        return ""
    return f"{v:.10g}" if isinstance(v, float) else str(v)


def _layout(ws, rows: list[list]) -> None:
    """Freeze the header row and size every column to its content (call before any append)."""
    ws.freeze_panes = "A2"
    widths: dict[int, int] = {}
    for row in rows:
        for i, v in enumerate(row):
            widths[i] = max(widths.get(i, 0), len(_text(v)))
    for i, w in widths.items():
        ws.column_dimensions[get_column_letter(i + 1)].width = min(
            WIDTH_MAX, max(WIDTH_MIN, w + 2)
        )


def _header(ws, headers: list[str]) -> list:
    """The header row, with the unit note on each time column's cell."""
    cells = []
    for h in headers:
        cell = WriteOnlyCell(ws, value=h)
        if h in UNIT_NOTES:
            cell.comment = Comment(UNIT_NOTES[h], "biped")
        cells.append(cell)
    return cells


def _sheet(wb: Workbook, title: str, headers: list[str], rows: list[list]) -> None:
    """One sheet: header row (frozen, with unit notes), then ``rows``; columns fitted."""
    ws = wb.create_sheet(title)
    _layout(ws, [headers, *rows])
    ws.append(_header(ws, headers))
    for row in rows:
        ws.append(row)


def write_intermediate(records: RunRecords, path: Path) -> None:
    """One sheet per episode, a row per counted step; physics columns after the thesis's."""
    steps = records.steps
    extra = [c for c in PHYSICS_COLUMNS if c in steps.columns]
    cols = [
        "random",
        "action",
        "state_deg",
        "next_state_deg",
        "reward",
        "epsilon",
        "time_s",
        "distance",
        *extra,
    ]
    headers = list(INTERMEDIATE_HEADERS) + [PHYSICS_HEADERS[c] for c in extra]
    counted = steps[steps["counted"]]
    by_episode = {
        ep: g[cols].to_numpy(dtype=object).tolist() for ep, g in counted.groupby("episode")
    }
    wb = Workbook(write_only=True)
    for ep in records.episodes["episode"]:
        _sheet(wb, sheet_name(int(ep)), headers, [_floats(r) for r in by_episode.get(ep, [])])
    _save(wb, path)


def _moves(g) -> list[list]:
    """The rows below a Final sheet's table: every move of the episode, lined up.

    One entry per move, the counted steps and then the uncounted goal move (App. D), so the
    three sequences have the same length, Iterations + 1 when the episode reached its goal.
    """
    starts = g["state_deg"].tolist() if g is not None else []
    taken = g["action"].astype(int).tolist() if g is not None else []
    nexts = g["next_state_deg"].tolist() if g is not None else []
    rows: list[list] = []
    for label, values in ((START_LABEL, starts), (ACTION_LABEL, taken), (NEXT_LABEL, nexts)):
        rows += [[], [label, ""], _floats(values)]
    return rows


def write_final(records: RunRecords, path: Path, actions: tuple[int, ...]) -> None:
    """One sheet per episode in the thesis layout (digest §5)."""
    steps, episodes, q = records.steps, records.episodes, records.q
    n_states, n_actions = q.shape[1], q.shape[2]
    headers = final_headers(n_states, n_actions)
    action_values = np.asarray(actions)
    groups = dict(tuple(steps.groupby("episode")))
    wb = Workbook(write_only=True)
    for i, ep in enumerate(episodes.itertuples(index=False)):
        table = q[i]
        best = table.max(axis=1)
        greedy = action_values[np.argmax(table, axis=1)]
        rows = []
        for s in range(n_states):
            head = (
                _floats([int(ep.iterations), ep.mean_random, ep.total_reward, ep.total_time_s])
                if s == 0
                else [None] * 4
            )
            tail = [int(a) for a in greedy] if s == 0 else []
            rows.append(head + table[s].tolist() + [float(best[s])] + tail)
        _sheet(wb, sheet_name(int(ep.episode)), headers, rows + _moves(groups.get(ep.episode)))
    _save(wb, path)


def write_graph(records: RunRecords, path: Path) -> None:
    """One sheet: a row per episode with its iterations, mean random, reward and time."""
    cols = ["episode", "iterations", "mean_random", "total_reward", "total_time_s"]
    rows = [
        _floats([int(e), int(n), *rest])
        for e, n, *rest in records.episodes[cols].itertuples(index=False)
    ]
    wb = Workbook(write_only=True)
    _sheet(wb, "Graph", list(GRAPH_HEADERS), rows)
    _save(wb, path)


def write_all(
    records: RunRecords,
    folder: Path,
    joint: str,
    phase: str,
    strides: int,
    actions: tuple[int, ...],
) -> dict[str, Path]:
    """Write the three workbooks of a run into ``folder``; return their paths by kind."""
    names = workbook_names(joint, phase, strides)
    paths = {kind: folder / name for kind, name in names.items()}
    write_intermediate(records, paths["Intermediate"])
    write_final(records, paths["Final"], actions)
    write_graph(records, paths["Graph"])
    return paths
