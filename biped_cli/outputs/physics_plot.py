"""The physics plot of a pybullet run: how each move went, against the joint's angle.

Three panels over every move of the run (the uncounted goal moves too): measured against
commanded angle (the compliance, eq. 5.14), the ZMP's margin to the support polygon's edge with
the stability margin from the config, and the joint torque. Falls are drawn in red, so a
reader sees at a glance where in its sweep the robot loses its balance.
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from biped_cli.learning.records import RunRecords
from biped_cli.outputs.plots import save_figure

PHYSICS_PLOT = "physics.png"
_NEEDED = ("commanded_deg", "measured_deg", "margin_m", "torque_nm", "stable")


def write_physics_plot(
    records: RunRecords, folder: Path, label: str, margin_m: float
) -> Path | None:
    """Write ``physics.png`` into ``folder``; None (nothing written) for a grid run."""
    steps = records.steps
    if not set(_NEEDED) <= set(steps.columns):
        return None
    moves = steps  # every move, the uncounted goal move included: physics ran it too
    fell = ~moves["stable"].astype(bool)
    groups = ((moves[~fell], "stable move", "tab:blue", "o"), (moves[fell], "fall", "red", "x"))
    fig = Figure(figsize=(7.5, 8.4))
    axes = fig.subplots(3, 1, sharex=True)
    fig.suptitle(f"{label}: physics of every move ({int(fell.sum())} falls in {len(moves)})")
    lo, hi = moves["commanded_deg"].min(), moves["commanded_deg"].max()
    axes[0].plot([lo, hi], [lo, hi], color="0.6", linewidth=1, label="measured = commanded")
    for part, name, color, marker in groups:
        if part.empty:
            continue
        x = part["measured_deg"]
        axes[0].scatter(part["commanded_deg"], x, s=12, color=color, marker=marker, label=name)
        axes[1].scatter(x, part["margin_m"] * 1e3, s=12, color=color, marker=marker, label=name)
        axes[2].scatter(x, part["torque_nm"], s=12, color=color, marker=marker, label=name)
    axes[1].axhline(margin_m * 1e3, color="k", linestyle=":", linewidth=1, label="required margin")
    axes[0].set_ylabel("Measured angle (deg)")
    axes[0].set_xlabel("Commanded angle (deg)")
    axes[0].xaxis.set_tick_params(labelbottom=True)
    axes[1].set_ylabel("ZMP margin to support edge (mm)")
    axes[2].set_ylabel("Joint torque (N m)")
    axes[2].set_xlabel("Measured joint angle (deg)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    path = folder / PHYSICS_PLOT
    save_figure(fig, path)
    return path
