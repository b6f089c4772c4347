"""A free walk's files, rendered from its records: Walk.xlsx, ticks.csv, plots, walk.gif.

The same file names as the guided thesis walk; the free walk's columns add what a walk in
3-D has (heading, sideways position, the capture-point adjustment), and its plots show the
footprints with their heading and the ZMP against the soles' support polygon.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from biped_cli.atomic import write_text
from biped_cli.locomotion.records import FreeWalkResult
from biped_cli.outputs.plots import save_figure
from biped_cli.outputs.sheets import add_sheet, workbook
from biped_cli.outputs.walk import RUN_HEADERS, TICKS_CSV, WALK_XLSX, _num
from biped_cli.outputs.walk_film import WALK_GIF, write_film

PLOTS = ("walk_progress.png", "walk_footprints.png", "walk_zmp.png")
STEP_HEADERS = (
    "Step", "Leg", "Start Time (s)", "End Time (s)", "Foot x (m)", "Foot y (m)",
    "Foot Heading (deg)", "Estimated Foot x (m)", "Estimated Foot y (m)", "Step Length (m)",
    "Step Adjustment (m)", "Looked", "Ball Found", "Estimated Distance to Stop (m)",
    "Min ZMP Margin (m)", "Max Torso Tilt (deg)", "Fell",
)  # fmt: skip


def write_workbook(path: Path, result: FreeWalkResult, label: dict, ball_xy, band) -> None:
    """Walk.xlsx: 'Steps' (a row per step) and 'Run' (outcome, labels, the push), each with
    its header row frozen and its columns sized to their content."""
    rows = [[s.stride, s.leg, _num(s.start_s), _num(s.end_s), _num(s.foot_true[0]),
             _num(s.foot_true[1]), _num(s.foot_true[2]), _num(s.foot_est[0]),
             _num(s.foot_est[1]), _num(s.step_m), _num(s.adjusted_m), s.looked,
             s.ball_found, _num(s.est_gap_m), _num(s.min_zmp_margin_m),
             _num(s.max_tilt_deg), s.fell] for s in result.strides]
    push = result.push or {}
    run = [[k, v] for k, v in {
        **label, "outcome": result.outcome.value, "reason": result.reason,
        "ball_x_m": _num(ball_xy[0]), "ball_y_m": _num(ball_xy[1]),
        "stop_band_low_m": band[0], "stop_band_high_m": band[1],
        "stop_gap_m": _num(result.stop_gap_m), "heading_error_deg": _num(result.heading_error_deg),
        "falls": result.falls, "steps": sum(not s.fell for s in result.strides),
        "ball_moved_m": _num(result.ball_moved_m), "turned_deg": _num(result.turned_deg),
        **{f"push_{k}": v for k, v in push.items()}}.items()]
    with workbook(path, len(STEP_HEADERS) * len(rows)) as wb:
        add_sheet(wb, "Steps", STEP_HEADERS, rows)
        add_sheet(wb, "Run", RUN_HEADERS, run)


def write_ticks(path: Path, result: FreeWalkResult) -> None:
    """ticks.csv: the recorded physics steps (every ``walk.tick_decimation``-th); the stage by
    name; no comment lines."""
    names = list(result.ticks)
    lines = [",".join(["stage"] + names)]
    cols = [result.ticks[n] for n in names]
    for stage, row in zip(result.stages, zip(*cols)):
        lines.append(",".join([stage] + [f"{v:.6g}" for v in row]))
    write_text(path, "\n".join(lines) + "\n")


def _title(label: dict, what: str) -> str:
    return f"{what} (robot {label['robot']}, guide {label['guide']})"


def plot_progress(path: Path, result: FreeWalkResult, label: dict, radius_m: float) -> None:
    """Distance from the torso to the ball over time, and the robot's estimate at each step."""
    t = result.ticks
    fig = Figure(figsize=(8, 4.2))
    ax = fig.add_subplot()
    d = np.hypot(t["ball_x_m"] - t["torso_x_m"], t["ball_y_m"] - t["torso_y_m"]) - radius_m
    ax.plot(t["t_s"], d, label="torso to the ball's surface (true)")
    ends = [s.end_s for s in result.strides]
    ax.plot(ends, [s.est_gap_m for s in result.strides], "x--",
            label="estimated distance still to walk to the stop")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("distance (m)")
    ax.set_title(_title(label, "Walk to the ball"))
    ax.legend(fontsize=8)
    save_figure(fig, path)


def _sole(x, y, yaw_deg, foot_m) -> np.ndarray:
    ahead, behind, half = foot_m
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    pts = [(ahead, half), (ahead, -half), (-behind, -half), (-behind, half)]
    return np.array([(x + c * a - s * b, y + s * a + c * b) for a, b in pts])


def plot_footprints(path: Path, result: FreeWalkResult, label: dict, ball_xy, radius_m: float
                    ) -> None:
    """Top view: each landed sole with its heading, the torso's path, the ball, the gap."""
    fig = Figure(figsize=(7.5, 6))
    ax = fig.add_subplot()
    for s in result.strides:
        x, y, yaw = s.foot_true
        if np.isfinite(x):
            colour = "tab:blue" if s.leg == "left" else "tab:orange"
            ax.add_patch(Polygon(_sole(x, y, yaw, result.foot_m), fill=False, edgecolor=colour))
            ax.annotate("", (x + 0.08 * math.cos(math.radians(yaw)),
                             y + 0.08 * math.sin(math.radians(yaw))), (x, y),
                        arrowprops={"arrowstyle": "->", "color": colour, "lw": 0.8})
    t = result.ticks
    ax.plot(t["torso_x_m"], t["torso_y_m"], color="0.5", lw=0.8, label="torso")
    ax.plot(t["com_x_m"], t["com_y_m"], color="tab:red", lw=0.6, label="CoM (true)")
    bx, by = t["ball_x_m"][-1], t["ball_y_m"][-1]
    ax.add_patch(Circle((bx, by), radius_m, color="tab:green", alpha=0.6, label="ball (end)"))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(_title(label, f"Footprints (blue left, orange right); stop gap "
                        f"{result.stop_gap_m:.3f} m, heading error "
                        f"{result.heading_error_deg:+.1f} deg"), fontsize=9)
    ax.legend(fontsize=8, loc="best")
    save_figure(fig, path)


def plot_zmp(path: Path, result: FreeWalkResult, label: dict) -> None:
    """The measured ZMP against its reference, and its margin inside the soles' polygon."""
    t = result.ticks
    fig = Figure(figsize=(9, 6))
    for k, axis in enumerate("xy"):
        ax = fig.add_subplot(3, 1, k + 1)
        ax.plot(t["t_s"], t[f"zmp_{axis}_m"], lw=0.5, label="measured ZMP (CoP)")
        ax.plot(t["t_s"], t[f"zmp_ref_{axis}_m"], lw=1.0, label="pattern's reference")
        ax.plot(t["t_s"], t[f"com_{axis}_m"], lw=1.0, label="CoM (true)")
        ax.set_ylabel(f"{axis} (m)")
        if k == 0:
            ax.legend(fontsize=7, ncol=3)
    ax = fig.add_subplot(3, 1, 3)
    margin = np.where(np.isfinite(t["zmp_margin_m"]), t["zmp_margin_m"], np.nan)
    ax.plot(t["t_s"], margin, lw=0.6)
    ax.axhline(0.0, color="tab:red", lw=0.8)
    ax.set_ylabel("margin (m)")
    ax.set_xlabel("time (s)")
    fig.suptitle(_title(label, "ZMP and the support polygon of the loaded soles (+ inside)"))
    save_figure(fig, path)


def write_free_outputs(folder: Path, result: FreeWalkResult, label: dict, ball_xy,
                       radius_m: float, fps: float, band: tuple[float, float]) -> None:
    """All of a free walk's files into ``folder``."""
    film_label = {"guide": label["guide"], "trajectory": f"free walker ({label['robot']})"}
    gap = (f": stop gap {result.stop_gap_m:.3f} m (band {band[0]:g}-{band[1]:g} m), heading "
           f"error {result.heading_error_deg:+.1f} deg" if np.isfinite(result.stop_gap_m)
           else f": {result.reason}" if result.reason else "")
    write_film(folder / WALK_GIF, result.film, film_label, fps,
               f"{result.outcome.value} after {len(result.strides)} steps{gap}",
               panels=("following camera", "torso camera (last look)"))
    write_workbook(folder / WALK_XLSX, result, label, ball_xy, band)
    write_ticks(folder / TICKS_CSV, result)
    plot_progress(folder / PLOTS[0], result, label, radius_m)
    plot_footprints(folder / PLOTS[1], result, label, ball_xy, radius_m)
    plot_zmp(folder / PLOTS[2], result, label)
