"""The thesis's three workbooks per run, rendered from the run records (digest §5, App. D).

* ``Intermediate_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode, a row per counted step.
* ``Final_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode: its figures, the Q table after it,
  the greedy action per state, and the start/action/next-state sequences below.
* ``Graph_<JOINT>_<phase>_<N>.xlsx`` — one sheet, a row per episode.

States are angles in degrees. The thesis's headers are kept exactly; the unit of each time
column is stated once, as a comment on its header cell (``UNIT_NOTES``, the README's units table),
and the plots of the same numbers use the same unit (``TIME_UNIT``). Every sheet has its columns
sized to their content and its header row frozen, so it prints and scrolls readably; the Final
sheets (46 columns for the hip) print landscape, one page wide, their header on every page.
The files are written by ``outputs.sheets`` (xlsxwriter, constant memory). The MATLAB
code leaks rows of longer earlier episodes into later sheets and once averages the wrong
variable; those slips are not reproduced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from biped_cli.learning.columns import PHYSICS_COLUMNS
from biped_cli.learning.records import RunRecords
from biped_cli.outputs.sheets import add_sheet, workbook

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


def _num(v):
    """A cell value: numpy scalars as Python numbers, NaN as an empty cell."""
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and v != v:
        return None
    return v


def _floats(values) -> list:
    return [_num(v) for v in values]


def _by_episode(frame, cols: list[str]) -> dict[int, list[list]]:
    """Each episode's rows of ``cols`` as Python values: one conversion of the whole frame,
    then slices (a groupby's per-episode conversions cost ten times as much)."""
    frame = frame.sort_values("episode", kind="stable")
    rows = frame[cols].to_numpy(dtype=object).tolist()
    if not rows:
        return {}
    episodes = frame["episode"].to_numpy()
    cuts = (np.flatnonzero(np.diff(episodes)) + 1).tolist()
    return {int(episodes[a]): rows[a:b] for a, b in zip([0, *cuts], [*cuts, len(rows)])}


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
    by_episode = _by_episode(counted, cols)
    with workbook(path, len(counted) * len(cols)) as wb:
        for ep in records.episodes["episode"]:
            add_sheet(wb, sheet_name(int(ep)), headers, by_episode.get(int(ep), []), UNIT_NOTES)


def _moves(moves: list[list]) -> list[list]:
    """The rows below a Final sheet's table: every move of the episode, lined up.

    ``moves`` holds (start, action, next) per move: the counted steps and then the uncounted
    goal move (App. D), so the three sequences have the same length, Iterations + 1 when the
    episode reached its goal.
    """
    rows: list[list] = []
    for k, label in enumerate((START_LABEL, ACTION_LABEL, NEXT_LABEL)):
        rows += [[], [label, ""], _floats([m[k] for m in moves])]
    return rows


def _final_table(ep, table: np.ndarray, action_values: np.ndarray) -> list[list]:
    """A Final sheet's table: the episode's figures, Q, its row maxima, the greedy actions."""
    best = table.max(axis=1).tolist()
    greedy = action_values[np.argmax(table, axis=1)].tolist()
    figures = _floats([int(ep.iterations), ep.mean_random, ep.total_reward, ep.total_time_s])
    rows = [figures + table[0].tolist() + [best[0]] + [int(a) for a in greedy]]
    rows += [[None] * 4 + q + [c] for q, c in zip(table[1:].tolist(), best[1:])]
    return rows


def write_final(records: RunRecords, path: Path, actions: tuple[int, ...]) -> None:
    """One sheet per episode in the thesis layout (digest §5), printed landscape, page-wide."""
    steps, episodes, q = records.steps, records.episodes, records.q
    headers = final_headers(q.shape[1], q.shape[2])
    action_values = np.asarray(actions)
    moves = _by_episode(steps.astype({"action": int}), ["state_deg", "action", "next_state_deg"])
    cells = q.shape[0] * q.shape[1] * (q.shape[2] + 2) + 3 * len(steps)
    with workbook(path, cells) as wb:
        for i, ep in enumerate(episodes.itertuples(index=False)):
            rows = _final_table(ep, q[i], action_values) + _moves(moves.get(int(ep.episode), []))
            add_sheet(wb, sheet_name(int(ep.episode)), headers, rows, UNIT_NOTES, wide=True)


def write_graph(records: RunRecords, path: Path) -> None:
    """One sheet: a row per episode with its iterations, mean random, reward and time."""
    cols = ["episode", "iterations", "mean_random", "total_reward", "total_time_s"]
    rows = [
        _floats([int(e), int(n), *rest])
        for e, n, *rest in records.episodes[cols].itertuples(index=False)
    ]
    with workbook(path, len(rows) * len(cols)) as wb:
        add_sheet(wb, "Graph", list(GRAPH_HEADERS), rows, UNIT_NOTES)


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
