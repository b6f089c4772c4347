"""The CI regression sweep: a small deterministic grid sweep summarised and held to a baseline.

``tests/baseline.json`` holds, per joint and stride count, the first-episode iterations (median
over seeds), the mean iterations of the later learning episodes, and the execution range, with
the tolerance of each metric stated in the file. ``python -m biped_cli.studies.regression FILE``
rewrites the baseline on purpose (``make baseline``).
"""

from __future__ import annotations

import json
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped_cli.atomic import write_text
from biped_cli.config import resolve
from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.sweep import SweepOptions, plan
from biped_cli.report.data import ResultSet, load

SEEDS = 3
STRIDES = (25, 50)
TOLERANCES = {  # absolute; the sweep is deterministic, so these only absorb float noise
    "first_iterations": 0,
    "mean_later_iterations": 0.01,
    "execution_min": 0,
    "execution_max": 0,
}


def run_sweep(results: Path) -> ResultSet:
    """Run the regression sweep (grid backend, no workbooks, one process) into ``results``."""
    config = resolve(None, {"run": {"backend": "grid", "seed": 0}})
    opts = SweepOptions(
        results=Path(results),
        seeds=SEEDS,
        study="thesis",
        jobs=1,
        workbooks="none",
        strides=STRIDES,
    )
    execute_plan(plan(config, opts), jobs=1)
    return load(results, config)


def summarize(rs: ResultSet) -> dict[str, dict[str, float]]:
    """``{"hip/25": {metric: value}}`` for every joint and stride count of the sweep."""
    out = {}
    for joint in rs.config.joints:
        for n in STRIDES:
            learn = rs.matrix(joint, "learning", n, "iterations")
            execute = rs.matrix(joint, "execution", n, "iterations")
            if not len(learn) or not len(execute):
                continue
            out[f"{joint}/{n}"] = {
                "first_iterations": float(np.median(learn[:, 0])),
                "mean_later_iterations": round(float(learn[:, 1:].mean()), 6),
                "execution_min": float(execute.min()),
                "execution_max": float(execute.max()),
            }
    return out


@dataclass(frozen=True)
class Moved:
    """One metric outside its tolerance (or missing)."""

    cell: str
    metric: str
    baseline: float | None
    now: float | None
    tolerance: float


def check(summary: dict, baseline: dict) -> list[Moved]:
    """Every metric of the baseline that moved beyond its tolerance, or disappeared."""
    tol = baseline["tolerances"]
    moved = []
    for cell, metrics in baseline["cells"].items():
        for metric, want in metrics.items():
            got = summary.get(cell, {}).get(metric)
            if got is None or abs(got - want) > tol[metric]:
                moved.append(Moved(cell, metric, want, got, tol[metric]))
    return moved


def table(moved: list[Moved]) -> str:
    """What moved, as a fixed-width table a CI log shows readably."""
    lines = [f"{'cell':<10} {'metric':<22} {'baseline':>10} {'now':>10} {'tolerance':>10}"]
    for m in moved:
        now = "missing" if m.now is None else f"{m.now:g}"
        lines.append(f"{m.cell:<10} {m.metric:<22} {m.baseline:>10g} {now:>10} {m.tolerance:>10g}")
    return "\n".join(lines)


def baseline_document(summary: dict) -> dict:
    """The baseline file's content for ``summary``."""
    return {
        "about": "biped CI regression baseline: grid backend, seeds 0-2, strides 25 and 50, "
        "all joints; regenerate on purpose with `make baseline`.",
        "tolerances": dict(TOLERANCES),
        "cells": summary,
    }


def main(argv: list[str] | None = None) -> int:
    """Regenerate the baseline file named on the command line."""
    args = sys.argv[1:] if argv is None else argv
    target = Path(args[0] if args else "tests/baseline.json")
    with tempfile.TemporaryDirectory() as tmp:
        summary = summarize(run_sweep(Path(tmp)))
    write_text(target, json.dumps(baseline_document(summary), indent=2) + "\n")
    print(f"wrote {target} ({len(summary)} cells)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
