"""The report's physics section: falls and joint tracking of the thesis-grid runs, per joint.

Only for runs whose records carry the physics columns (the pybullet backend). Every fall of
every run is counted here, so a reader of the report sees them without opening a workbook.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from biped_cli.learning.records import DamagedRunError, RunRecords
from biped_cli.report.data import ResultSet, RunEntry
from biped_cli.report.doc import Block, Heading, Para, Table
from biped_cli.report.fmt import fmt

HEADER = (
    "Joint",
    "Phase",
    "Runs",
    "Moves",
    "Falls",
    "Runs with a fall",
    "Max |measured - commanded| (deg)",
    "Smallest support margin (m)",
    "Max |joint torque| (N m)",
)


def _steps(rs: ResultSet, run: RunEntry) -> pd.DataFrame | None:
    cols = ["counted", "stable", "commanded_deg", "measured_deg", "margin_m", "torque_nm"]
    try:
        steps = RunRecords.read_steps(run.folder, tuple(cols))
    except DamagedRunError as exc:
        rs.skip(run, str(exc))
        return None
    return steps if set(cols) <= set(steps.columns) else None


def physics_rows(rs: ResultSet) -> list[tuple[str, ...]]:
    """One row per joint and phase with physics records (none for grid runs)."""
    rows = []
    for joint in rs.config.joints:
        for phase in ("learning", "execution"):
            runs = [r for n in rs.strides(joint, phase) for r in rs.select(joint, phase, n)]
            frames = [s for s in (_steps(rs, r) for r in runs) if s is not None]
            if not frames:
                continue
            falls = [int((~f["stable"].astype(bool)).sum()) for f in frames]
            moves = sum(int(f["counted"].astype(bool).sum()) for f in frames)
            steps = pd.concat(frames, ignore_index=True)
            gap = (steps["measured_deg"] - steps["commanded_deg"]).abs().max()
            stable = steps[steps["stable"].astype(bool)]
            margin = stable["margin_m"].min() if len(stable) else np.nan
            rows.append(
                (
                    joint,
                    phase,
                    str(len(frames)),
                    str(moves),
                    str(sum(falls)),
                    str(sum(f > 0 for f in falls)),
                    f"{gap:.3f}",
                    f"{margin:.4f}",
                    fmt(float(steps["torque_nm"].abs().max())),
                )
            )
    return rows


def physics_blocks(rs: ResultSet) -> list[Block]:
    """The section, or nothing when no run has physics records."""
    rows = physics_rows(rs)
    if not rows:
        return []
    return [
        Heading("Physics: falls and joint tracking"),
        Para(
            "From every thesis-grid run's step records (steps.csv): the counted moves, the "
            "falls (unstable moves, each undone and recorded in the Intermediate workbook with "
            "Stable = False), the largest gap between the measured and the commanded joint "
            "angle, the smallest ZMP margin to the support polygon's edge over the stable "
            "moves, and the largest joint torque."
        ),
        Table(HEADER, tuple(rows)),
    ]
