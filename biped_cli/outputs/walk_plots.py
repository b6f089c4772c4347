"""The guided walk's three plots, rendered from its records: progress, joints, footprints.

Each plot names the guide and the trajectory it was walked with; lengths are simulation truth
unless labelled as the robot's estimate. matplotlib is imported when a plot is drawn.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from biped_cli.locomotion.records import STAGES, WalkResult

PLOTS = ("walk_progress.png", "walk_joints.png", "walk_footprints.png")
SIDES_COLOUR = {"left": "tab:blue", "right": "tab:orange"}


def _title(label: dict, what: str) -> str:
    return f"{what} (trajectory {label['trajectory']}, guide {label['guide']})"


def scored_tick(result: WalkResult) -> int | None:
    """Index of the last tick before any kick: where the stop was scored (None: no ticks)."""
    stage = result.ticks.get("stage")
    if stage is None or not len(stage):
        return None
    before = np.flatnonzero(stage != STAGES["kick"])
    return int(before[-1]) if before.size else None


def plot_progress(path: Path, result: WalkResult, label: dict, stop_band_m=None) -> None:
    """Two panels on one time axis: where the torso and the ball are (x, m), and the gap
    from the leading toe to the ball's surface at each touchdown, estimated by the robot and
    true, against the stop band."""
    from matplotlib.figure import Figure

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    where, gap = fig.subplots(2, 1, sharex=True)
    t = result.ticks["t_s"]
    where.plot(t, result.ticks["torso_x_m"], label="torso x")
    if "ball_x_m" in result.ticks and np.isfinite(result.ticks["ball_x_m"]).any():
        where.plot(t, result.ticks["ball_x_m"], color="tab:green", label="ball centre x")
    where.set_ylabel("position along the walk, x (m)")
    where.legend(loc="upper left", fontsize=8)
    where.set_title(_title(label, "Walk to the ball"))
    ends = [s.end_s for s in result.strides]
    gap.plot(ends, [s.true_distance_m for s in result.strides], "o-", label="true")
    gap.plot(ends, [s.est_distance_m for s in result.strides], "x--",
             label="robot's estimate (odometry and looks)")
    if stop_band_m is not None:
        gap.axhspan(*stop_band_m, color="green", alpha=0.15,
                    label=f"stop band {stop_band_m[0]:g}-{stop_band_m[1]:g} m")
    if np.isfinite(result.stop_gap_m):
        gap.axhline(result.stop_gap_m, color="black", lw=0.8, ls=":",
                    label=f"gap at the stop {result.stop_gap_m:.3f} m")
    gap.set_xlabel("time (s)")
    gap.set_ylabel("leading toe to ball surface (m)")
    gap.legend(loc="upper right", fontsize=8)
    save_figure(fig, path)


def plot_joints(path: Path, result: WalkResult, label: dict) -> None:
    """Commanded vs measured angle of each pitch joint of both legs."""
    from matplotlib.figure import Figure

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(10, 7), layout="constrained")
    t = result.ticks["t_s"]
    axes = fig.subplots(2, 3, sharex=True)
    for k, ax in enumerate(axes.flat):
        side, joint = ("left", "right")[k // 3], ("hip_pitch", "knee_pitch", "ankle_pitch")[k % 3]
        name = f"{side}_{joint}"
        ax.plot(t, result.ticks[f"cmd_{name}_deg"], label="commanded")
        ax.plot(t, result.ticks[f"q_{name}_deg"], label="measured", alpha=0.8)
        ax.set_title(name.replace("_", " "), fontsize=9)
        if k >= 3:
            ax.set_xlabel("time (s)", fontsize=8)
        if k % 3 == 0:
            ax.set_ylabel("angle (deg)", fontsize=8)
        if k == 0:
            ax.legend(fontsize=7)
    fig.suptitle(_title(label, "Pitch joints"))
    save_figure(fig, path)


def plot_footprints(path: Path, result: WalkResult, label: dict, ball_xy, radius_m: float,
                    foot_m: tuple[float, float], half_width_m: float = 0.045) -> None:
    """Top view: where each foot landed (sole outlines), the ball where it was at the stop,
    and the stop gap marked from the leading toe to the ball's surface."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, Rectangle

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(7.5, 3.8), layout="constrained")
    ax = fig.add_subplot()
    ahead, behind = foot_m
    for s in result.strides:
        x, y = s.foot_xy_m
        if np.isfinite(x):
            ax.add_patch(Rectangle((x - behind, y - half_width_m), ahead + behind,
                                   2 * half_width_m, fill=False, edgecolor=SIDES_COLOUR[s.leg]))
    ball = _ball_at_stop(result, ball_xy)
    if ball is not None:
        ax.add_patch(Circle(ball, radius_m, color="tab:green", alpha=0.6))
        if np.isfinite(result.stop_gap_m):
            surface = ball[0] - radius_m
            toe = surface - result.stop_gap_m
            ax.annotate("", (surface, ball[1]), (toe, ball[1]),
                        arrowprops={"arrowstyle": "<->", "color": "black", "lw": 1.0})
            ax.axvline(toe, color="black", lw=0.6, ls=":")
            ax.text(0.5 * (toe + surface), ball[1] + radius_m + 0.03,
                    f"gap {result.stop_gap_m:.3f} m", ha="center", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlim(-0.3, (ball[0] + radius_m + 0.2) if ball is not None else 3.0)
    ax.set_ylim(-0.4, 0.4)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(_title(label, "Footprints (blue left, orange right), the ball and the gap"),
                 fontsize=10)
    save_figure(fig, path)


def _ball_at_stop(result: WalkResult, ball_xy) -> tuple[float, float] | None:
    """Where the ball was when the stop was scored (it may have been pushed), else where it
    was put."""
    k = scored_tick(result)
    if k is not None and "ball_x_m" in result.ticks and np.isfinite(result.ticks["ball_x_m"][k]):
        return float(result.ticks["ball_x_m"][k]), float(result.ticks["ball_y_m"][k])
    return None if ball_xy is None else (float(ball_xy[0]), float(ball_xy[1]))
