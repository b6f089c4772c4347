"""A walk's files, rendered from its records: Walk.xlsx, ticks.csv and three plots.

Every file names the guide (sagittal or none) and the trajectory (tables or gait) it was
walked with.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from biped_cli.atomic import write_text
from biped_cli.locomotion.records import STAGES, TICK_FIELDS, WalkResult
from biped_cli.outputs.sheets import add_sheet, workbook
from biped_cli.outputs.walk_film import WALK_GIF, write_film

WALK_XLSX, TICKS_CSV = "Walk.xlsx", "ticks.csv"
PLOTS = ("walk_progress.png", "walk_joints.png", "walk_footprints.png")
STRIDE_HEADERS = (
    "Stride", "Leg", "Start Time (s)", "End Time (s)", "Torso x (m)", "Step Length (m)",
    "Estimated Distance to Ball (m)", "True Distance to Ball (m)", "Ball Found",
    "Min ZMP Margin (m)", "Max Torso Pitch (deg)", "Fell",
)  # fmt: skip
RUN_HEADERS = ("Quantity", "Value")


def _num(v: float) -> float | None:
    """A number for a spreadsheet cell: None for nan and infinities."""
    return None if v is None or not math.isfinite(v) else round(float(v), 6)


def run_rows(result: WalkResult, label: dict, ball_xy=None,
             stop_band_m: tuple[float, float] | None = None) -> list[list]:
    """The Run sheet's rows: labels, where the ball was and the band, outcome, the kick."""
    where = {} if ball_xy is None else {"ball_x_m": _num(ball_xy[0]), "ball_y_m": _num(ball_xy[1])}
    band = {} if stop_band_m is None else {"stop_band_low_m": _num(stop_band_m[0]),
                                           "stop_band_high_m": _num(stop_band_m[1])}
    kick = {} if result.kick is None else {
        "kick_touched": result.kick["touched"], "kick_roll_m": _num(result.kick["roll_m"]),
        "kick_fell": result.kick["fell"]}
    run = {**label, **where, **band, "outcome": result.outcome.value,
           "stop_gap_m": _num(result.stop_gap_m), "ball_moved_m": _num(result.ball_moved_m),
           "falls": result.falls, "strides": sum(not s.fell for s in result.strides), **kick}
    return [[k, v] for k, v in run.items()]


def write_workbook(path: Path, result: WalkResult, label: dict, ball_xy=None,
                   stop_band_m: tuple[float, float] | None = None) -> None:
    """Walk.xlsx: sheet Strides (a row per stride) and sheet Run (``run_rows``), each with
    its header row frozen and its columns sized to their content."""
    strides = [[s.stride, s.leg, _num(s.start_s), _num(s.end_s), _num(s.torso_x_m),
                _num(s.step_m), _num(s.est_distance_m), _num(s.true_distance_m),
                bool(s.ball_found), _num(s.min_zmp_margin_m), _num(s.max_pitch_deg), bool(s.fell)]
               for s in result.strides]
    with workbook(path, 12 * len(strides)) as wb:
        add_sheet(wb, "Strides", STRIDE_HEADERS, strides)
        add_sheet(wb, "Run", RUN_HEADERS, run_rows(result, label, ball_xy, stop_band_m))


def write_ticks(path: Path, result: WalkResult, label: dict, every: int) -> None:
    """ticks.csv: every ``every``-th physics step, one column per recorded quantity; the
    stage by name, and no comment line (the labels are in run.json), so ``pandas.read_csv``
    reads it as it is."""
    names = {code: name for name, code in STAGES.items()}
    cols = [result.ticks[name][::every] for name in TICK_FIELDS]
    stage = TICK_FIELDS.index("stage")
    lines = [",".join(TICK_FIELDS)]
    lines += [",".join(names.get(int(v), str(v)) if i == stage else f"{v:.6g}"
                       for i, v in enumerate(row)) for row in zip(*cols)]
    write_text(path, "\n".join(lines) + "\n")


def _title(label: dict, what: str) -> str:
    return f"{what} (trajectory {label['trajectory']}, guide {label['guide']})"


def plot_progress(path: Path, result: WalkResult, label: dict) -> None:
    """Torso x (every step) and distance to the ball (estimated and true, per stride)."""
    from matplotlib.figure import Figure

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(7.5, 4.2))
    ax = fig.add_subplot()
    ax.plot(result.ticks["t_s"], result.ticks["torso_x_m"], label="torso x (m)")
    ends = [s.end_s for s in result.strides]
    ax.plot(ends, [s.true_distance_m for s in result.strides], "o-", label="true distance (m)")
    ax.plot(ends, [s.est_distance_m for s in result.strides], "x--",
            label="estimated distance (m)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("m")
    ax.set_title(_title(label, "Walk to the ball"))
    ax.legend()
    save_figure(fig, path)


def plot_joints(path: Path, result: WalkResult, label: dict) -> None:
    """Commanded vs measured angle of each pitch joint of both legs."""
    from matplotlib.figure import Figure

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(10, 7))
    t = result.ticks["t_s"]
    names = [f"{s}_{j}" for s in ("left", "right") for j in ("hip_pitch", "knee_pitch",
                                                            "ankle_pitch")]
    for k, name in enumerate(names):
        ax = fig.add_subplot(2, 3, k + 1)
        ax.plot(t, result.ticks[f"cmd_{name}_deg"], label="commanded")
        ax.plot(t, result.ticks[f"q_{name}_deg"], label="measured", alpha=0.8)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("time (s)", fontsize=8)
        if k == 0:
            ax.set_ylabel("deg")
            ax.legend(fontsize=7)
    fig.suptitle(_title(label, "Joint angles"))
    save_figure(fig, path)


def plot_footprints(path: Path, result: WalkResult, label: dict, ball_xy, radius_m: float,
                    foot_m: tuple[float, float]) -> None:
    """Top view: where each foot landed (sole outlines) and the ball."""
    from matplotlib.figure import Figure

    from biped_cli.outputs.plots import save_figure

    fig = Figure(figsize=(7.5, 3.5))
    ax = fig.add_subplot()
    ahead, behind = foot_m
    for s in result.strides:
        x, y = s.foot_xy_m
        if np.isfinite(x):
            colour = "tab:blue" if s.leg == "left" else "tab:orange"
            ax.add_patch(_rect(x - behind, y - 0.045, ahead + behind, 0.09, colour))
    if ball_xy is not None:
        from matplotlib.patches import Circle

        ax.add_patch(Circle(ball_xy, radius_m, color="tab:green", alpha=0.6))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlim(-0.3, (ball_xy[0] + 0.3) if ball_xy is not None else 3.0)
    ax.set_ylim(-0.4, 0.4)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(_title(label, "Footprints (blue left, orange right) and the ball"))
    save_figure(fig, path)


def _rect(x, y, w, h, colour):
    from matplotlib.patches import Rectangle

    return Rectangle((x, y), w, h, fill=False, edgecolor=colour)


def write_walk_outputs(folder: Path, result: WalkResult, label: dict, ball_xy, radius_m: float,
                       foot_m: tuple[float, float], every: int, fps: float = 5.0,
                       stop_band_m: tuple[float, float] | None = None) -> None:
    """All of a walk's files into ``folder`` (matplotlib is imported here, for the plots)."""
    write_film(folder / WALK_GIF, result.film, label, fps)
    write_workbook(folder / WALK_XLSX, result, label, ball_xy, stop_band_m)
    write_ticks(folder / TICKS_CSV, result, label, every)
    plot_progress(folder / PLOTS[0], result, label)
    plot_joints(folder / PLOTS[1], result, label)
    plot_footprints(folder / PLOTS[2], result, label, ball_xy, radius_m, foot_m)
