"""The reference `bench_learn.py` measures `biped learn` against: a plain script doing the same job.

    python benchmarks/learn_reference.py OUT_FOLDER [--strides 200] [--seed 0] [--in-memory]

An independent pure-Python replica of the thesis's hip learning on its grid (App. D: 21 states
from -45 to 45 deg, actions {0, 1}, stay limit 3, reward exp(-0.99 (goal - s)), alpha 0.99,
gamma 0.9, epsilon 0.5 reset every episode and x0.98 per counted step, floor 1e-5, exploit in
the last episode), then the three workbooks of the same shape written with xlsxwriter's
defaults, or with ``--in-memory`` in its fastest mode (a sheet per episode: Intermediate a row
per counted step, Final the Q table and the move sequences; Graph a row per episode) and three
matplotlib plots like the project's (same figure size and resolution). It imports nothing of
the project. It prints the cells written.
"""

from __future__ import annotations

import argparse
import math
import random
import sys
import time
from pathlib import Path

N_STATES, ACTIONS, STAY_LIMIT = 21, (0, 1), 3
ALPHA, GAMMA, EPSILON, DECAY, FLOOR, RATE = 0.99, 0.9, 0.5, 0.98, 1e-5, 0.99
GRID = [-45.0 + 90.0 * i / (N_STATES - 1) for i in range(N_STATES)]
GOAL = N_STATES - 1


def episode(q: list[list[float]], rng: random.Random, last: bool) -> list[tuple]:
    """One learning episode from state 0; its moves (r, a, s, s2, reward, eps, t, dist, counted)."""
    s, eps, stays, t, moves = 0, EPSILON, 0, 0.0, []
    while True:
        t0 = time.perf_counter()
        r = rng.random()
        if r > eps or last:
            a = q[s].index(max(q[s]))
        else:
            a = min(int(rng.random() * len(ACTIONS)), len(ACTIONS) - 1)
        target = min(s + ACTIONS[a], GOAL)
        if target == s:
            stays += 1
            if stays >= STAY_LIMIT:
                target, stays = s + 1, 0
        reward = math.exp(-RATE * (GOAL - s))
        if target == GOAL:  # the goal move: not counted, no update
            moves.append((r, ACTIONS[a], GRID[s], GRID[target], reward, eps, t, GOAL - s, False))
            return moves
        q[s][a] += ALPHA * (reward + GAMMA * max(q[target]) - q[s][a])
        eps *= DECAY
        t += time.perf_counter() - t0
        moves.append((r, ACTIONS[a], GRID[s], GRID[target], reward, eps, t, GOAL - s, True))
        s = target
        if eps < FLOOR:
            return moves


def learn(strides: int, seed: int) -> tuple[list[list[tuple]], list[list[list[float]]]]:
    """Every episode's moves and the Q table after each."""
    rng = random.Random(seed)
    q = [[0.0] * len(ACTIONS) for _ in range(N_STATES)]
    runs, tables = [], []
    for ep in range(1, strides + 1):
        runs.append(episode(q, rng, ep == strides))
        tables.append([row[:] for row in q])
    return runs, tables


def _sheet(wb, title: str, rows: list[list]) -> int:
    ws = wb.add_worksheet(title)
    cells = 0
    for r, row in enumerate(rows):
        ws.write_row(r, 0, row)
        cells += sum(v is not None for v in row)
    return cells


def write_workbooks(out: Path, runs, tables, options: dict) -> int:
    """The three workbooks; the number of cells written."""
    import xlsxwriter

    cells = 0
    head = ["Random Number", "Current Action", "Current State", "Next State", "Reward",
            "Epsilon", "Time", "Distance"]
    wb = xlsxwriter.Workbook(str(out / "Intermediate.xlsx"), options)
    for ep, moves in enumerate(runs, 1):
        cells += _sheet(wb, f"Episode {ep}", [head] + [list(m[:8]) for m in moves if m[8]])
    wb.close()
    wb = xlsxwriter.Workbook(str(out / "Final.xlsx"), options)
    final_head = (["Iterations", "Mean Random", "Total Reward", "Total Time", "Q(:,1)", "Q(:,2)",
                   "C"] + [f"Action {k + 1}" for k in range(N_STATES)])
    for ep, (moves, q) in enumerate(zip(runs, tables), 1):
        counted = [m for m in moves if m[8]]
        figures = [len(counted), sum(m[0] for m in counted) / max(len(counted), 1),
                   sum(m[4] for m in counted), counted[-1][6] if counted else 0.0]
        greedy = [ACTIONS[row.index(max(row))] for row in q]
        rows = [final_head, figures + q[0] + [max(q[0])] + greedy]
        rows += [[None] * 4 + row + [max(row)] for row in q[1:]]
        for label, k in (("Start State :", 2), ("Action Taken :", 1), ("Next State :", 3)):
            rows += [[], [label, ""], [m[k] for m in moves]]
        cells += _sheet(wb, f"Episode {ep}", rows)
    wb.close()
    wb = xlsxwriter.Workbook(str(out / "Graph.xlsx"), options)
    rows = [["Episodes", "Iterations", "Mean Random", "Total Rewards", "Total Time"]]
    for ep, moves in enumerate(runs, 1):
        counted = [m for m in moves if m[8]]
        rows.append([ep, len(counted), sum(m[0] for m in counted) / max(len(counted), 1),
                     sum(m[4] for m in counted), counted[-1][6] if counted else 0.0])
    cells += _sheet(wb, "Graph", rows)
    wb.close()
    return cells


def write_plots(out: Path, runs) -> None:
    """Iterations, mean random and total reward, and total time against the episode."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    x = list(range(1, len(runs) + 1))
    counted = [[m for m in moves if m[8]] for moves in runs]
    series = {
        "iterations": [[len(c) for c in counted]],
        "random_reward": [[sum(m[0] for m in c) / max(len(c), 1) for c in counted],
                          [sum(m[4] for m in c) for c in counted]],
        "total_time": [[c[-1][6] if c else 0.0 for c in counted]],
    }
    for name, ys in series.items():
        fig = Figure(figsize=(7.5, 4.2))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        for y in ys:
            ax.plot(x, y, "o-", markersize=3, linewidth=1)
        if name == "total_time":
            ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel("Episode (stride)")
        ax.grid(True, alpha=0.3)
        fig.savefig(out / f"{name}.png", format="png", dpi=150, bbox_inches="tight")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--strides", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--in-memory", action="store_true", help="xlsxwriter's in_memory mode")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    runs, tables = learn(args.strides, args.seed)
    cells = write_workbooks(args.out, runs, tables, {"in_memory": args.in_memory})
    write_plots(args.out, runs)
    print(f"cells {cells}", file=sys.stderr)


if __name__ == "__main__":
    main()
