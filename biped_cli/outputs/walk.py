"""A walk's files, rendered from its records: Walk.xlsx, ticks.csv, three plots and the film.

Every file names the guide (sagittal or none) and the trajectory (tables or gait) it was
walked with. One term throughout: a *step* is one leg's swing from lift-off to touchdown (the
thesis's *strides* are learning episodes, ``walk.table_strides``).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from biped_cli.atomic import write_text
from biped_cli.locomotion.records import STAGES, TICK_FIELDS, WalkResult
from biped_cli.outputs.sheets import add_sheet, workbook
from biped_cli.outputs.walk_film import WALK_GIF, write_film
from biped_cli.outputs.walk_plots import PLOTS, plot_footprints, plot_joints, plot_progress

WALK_XLSX, TICKS_CSV = "Walk.xlsx", "ticks.csv"
STEP_HEADERS = (
    "Step", "Leg", "Start Time (s)", "End Time (s)", "Torso x (m)", "Step Length (m)",
    "Estimated Distance to Ball (m)", "True Distance to Ball (m)", "Ball Found",
    "Min ZMP Margin (m)", "Median ZMP Margin (m)", "Max |Torso Pitch| (deg)", "Fell",
)  # fmt: skip
RUN_HEADERS = ("Quantity", "Value")
#: what ticks.csv's columns mean, for run.json (``ticks_csv``): units are in the names
TICK_CONVENTIONS = {
    "axes": "world frame: x ahead of the robot's start (the walk's direction), y to its left, "
            "z up; the ankles start at x = 0",
    "torso_pitch_deg": "+ leaning forward (the IMU's pitch); Walk.xlsx's Max |Torso Pitch| "
                       "is its largest magnitude in a step",
    "zmp_x_m": "centre of pressure of the foot contacts (x), simulation contact forces",
    "zmp_margin_m": "fore-aft distance of the ZMP inside the support polygon of the soles in "
                    "contact, their rectangles (+ inside; sagittal, the guide holds the rest)",
    "ball_x_m, ball_y_m": "the ball's centre, simulation truth (a pushed or kicked ball moves)",
    "stage": "stand, walk, stop, still, kick",
    "cmd_*_deg, q_*_deg": "commanded and measured joint angles, URDF sign (+ about the axis)",
    "contact_left, contact_right": "1 while the debounced foot force sensor says loaded",
    "every": "every walk.tick_decimation-th physics step",
}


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
           "falls": result.falls, "steps": sum(not s.fell for s in result.strides), **kick}
    return [[k, v] for k, v in run.items()]


def median_margin(result: WalkResult, step) -> float:
    """The median ZMP margin (m) over a step's walking ticks; nan without any."""
    t, margin = result.ticks.get("t_s"), result.ticks.get("zmp_margin_m")
    if t is None or margin is None:
        return float("nan")
    during = ((t >= step.start_s) & (t <= step.end_s) & (result.ticks["stage"] == STAGES["walk"])
              & np.isfinite(margin))
    return float(np.median(margin[during])) if during.any() else float("nan")


def write_workbook(path: Path, result: WalkResult, label: dict, ball_xy=None,
                   stop_band_m: tuple[float, float] | None = None) -> None:
    """Walk.xlsx: sheet Steps (a row per step) and sheet Run (``run_rows``), each with
    its header row frozen and its columns sized to their content."""
    steps = [[s.stride, s.leg, _num(s.start_s), _num(s.end_s), _num(s.torso_x_m),
              _num(s.step_m), _num(s.est_distance_m), _num(s.true_distance_m),
              bool(s.ball_found), _num(s.min_zmp_margin_m), _num(median_margin(result, s)),
              _num(s.max_pitch_deg), bool(s.fell)]
             for s in result.strides]
    with workbook(path, len(STEP_HEADERS) * len(steps)) as wb:
        add_sheet(wb, "Steps", STEP_HEADERS, steps)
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


def ending(result: WalkResult, stop_band_m=None) -> str:
    """What the film's last frame says: the outcome, the gap against the band, the kick."""
    steps = sum(not s.fell for s in result.strides)
    head = f"{result.outcome} after {steps} steps"
    if result.fall_reason:
        head += f": {result.fall_reason}"
    elif math.isfinite(result.stop_gap_m):
        band = "" if stop_band_m is None else f" (band {stop_band_m[0]:g}-{stop_band_m[1]:g} m)"
        head += f": stop gap {result.stop_gap_m:.3f} m{band}, leading toe to ball surface"
        if result.ball_moved_m > 0.01:
            head += f"; the ball was pushed {result.ball_moved_m:.2f} m"
    if result.kick is None:
        return head
    k = result.kick
    kick = ("kick: fell" if k["fell"] else "kick: the foot missed the ball" if not k["touched"]
            else f"kick: the {k['leg']} foot sent the ball {k['roll_m']:.2f} m")
    return f"{head}\n{kick}"


def write_walk_outputs(folder: Path, result: WalkResult, label: dict, ball_xy, radius_m: float,
                       foot_m: tuple[float, float], every: int, fps: float = 5.0,
                       stop_band_m: tuple[float, float] | None = None) -> None:
    """All of a walk's files into ``folder`` (matplotlib is imported here, for the plots).
    walk.gif is written on a thread of its own meanwhile: it first waits for a film still
    being drawn (``locomotion.film.PendingFilm``), and Pillow lets go of the interpreter while
    it quantizes and encodes; its error, if any, is raised once the rest is written."""
    with ThreadPoolExecutor(1, "walk.gif") as gif:
        film = gif.submit(write_film, folder / WALK_GIF, result.film, label, fps,
                          ending(result, stop_band_m))
        write_workbook(folder / WALK_XLSX, result, label, ball_xy, stop_band_m)
        write_ticks(folder / TICKS_CSV, result, label, every)
        plot_progress(folder / PLOTS[0], result, label, stop_band_m)
        plot_joints(folder / PLOTS[1], result, label)
        plot_footprints(folder / PLOTS[2], result, label, ball_xy, radius_m, foot_m)
        film.result()
