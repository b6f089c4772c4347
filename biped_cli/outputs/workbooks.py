"""The thesis's three workbooks per run, rendered from the run records (digest §5, App. D).

* ``Intermediate_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode, a row per counted step.
* ``Final_<JOINT>_<phase>_<N>.xlsx`` — a sheet per episode: its figures, the Q table after it,
  the greedy action per state, and the start/action/next-state sequences below.
* ``Graph_<JOINT>_<phase>_<N>.xlsx`` — one sheet, a row per episode.

States are angles in degrees. The MATLAB code leaks rows of longer earlier episodes into
later sheets and once averages the wrong variable; those slips are not reproduced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from openpyxl import Workbook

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
        ws = wb.create_sheet(sheet_name(int(ep)))
        ws.append(headers)
        for row in by_episode.get(ep, []):
            ws.append(_floats(row))
    _save(wb, path)


def write_final(records: RunRecords, path: Path, actions: tuple[int, ...]) -> None:
    """One sheet per episode in the thesis layout (digest §5)."""
    steps, episodes, q = records.steps, records.episodes, records.q
    n_states, n_actions = q.shape[1], q.shape[2]
    headers = final_headers(n_states, n_actions)
    action_values = np.asarray(actions)
    groups = dict(tuple(steps.groupby("episode")))
    wb = Workbook(write_only=True)
    for i, ep in enumerate(episodes.itertuples(index=False)):
        ws = wb.create_sheet(sheet_name(int(ep.episode)))
        ws.append(headers)
        table = q[i]
        best = table.max(axis=1)
        greedy = action_values[np.argmax(table, axis=1)]
        for s in range(n_states):
            head = (
                _floats([int(ep.iterations), ep.mean_random, ep.total_reward, ep.total_time_s])
                if s == 0
                else [None] * 4
            )
            tail = [int(a) for a in greedy] if s == 0 else []
            ws.append(head + table[s].tolist() + [float(best[s])] + tail)
        g = groups.get(ep.episode)
        starts = g["state_deg"].tolist() if g is not None else []
        taken = g.loc[g["counted"], "action"].astype(int).tolist() if g is not None else []
        nexts = g["next_state_deg"].tolist() if g is not None else []
        for label, values in ((START_LABEL, starts), (ACTION_LABEL, taken), (NEXT_LABEL, nexts)):
            ws.append([])
            ws.append([label, ""])
            ws.append(values)
    _save(wb, path)


def write_graph(records: RunRecords, path: Path) -> None:
    """One sheet: a row per episode with its iterations, mean random, reward and time."""
    wb = Workbook(write_only=True)
    ws = wb.create_sheet("Graph")
    ws.append(list(GRAPH_HEADERS))
    for ep in records.episodes.itertuples(index=False):
        ws.append(
            _floats(
                [
                    int(ep.episode),
                    int(ep.iterations),
                    ep.mean_random,
                    ep.total_reward,
                    ep.total_time_s,
                ]
            )
        )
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
