"""Walk to the ball at 20 positions (0.8-3.0 m toe-to-ball, lateral -0.1..0.1 m) with the
table strides and with the continuous gait; print one table per trajectory.

Run from the checkout root: PYTHONPATH=. python benchmarks/walk_positions.py  (about a
minute per trajectory; without PYTHONPATH a worktree runs the editable install's code)
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from biped_cli.config import resolve
from biped_cli.experiments.walk import reference
from biped_cli.locomotion.walking import walk

START_TOE_M = 0.15  # ankles at x = 0, the sole reaches 0.15 m ahead


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--offset", type=float, default=0.0,
                        help="shift every distance by this (m): a grid to calibrate on")
    parser.add_argument("--aim", type=float, default=None,
                        help="the stop's aim (m): walk.stop_aim_tables_m / stop_aim_gait_m")
    parser.add_argument("--trajectory", choices=("tables", "gait", "both"), default="both")
    args = parser.parse_args()
    aims = {} if args.aim is None else {"stop_aim_tables_m": args.aim, "stop_aim_gait_m": args.aim}
    base = resolve(None, {"run": {"scenario": "bench"}, "walk": aims})
    store = Path(tempfile.mkdtemp()) / "lookup.sqlite"
    r = base.vision.ball_radius_m
    kinds = ("tables", "gait") if args.trajectory == "both" else (args.trajectory,)
    for kind in kinds:
        cfg = dataclasses.replace(base, walk=dataclasses.replace(base.walk, trajectory=kind))
        ref, slip, _ = reference(cfg, store)
        lo, hi = cfg.walk.stop_band_m
        print(f"\n### trajectory {kind}, guide {cfg.walk.guide}\n")
        print("| D (m) | y (m) | outcome | gap (m) | band | strides | ball touched "
              "| ball moved (m) | wall (s) |")
        print("|---|---|---|---|---|---|---|---|---|")
        gaps, ok, falls, touched = [], 0, 0, 0
        for k, d in enumerate(np.linspace(0.8, 3.0, 20) + args.offset):
            y = (-0.1, -0.05, 0.0, 0.05, 0.1)[k % 5]
            x = START_TOE_M + d + r
            res = walk(cfg, ref, (x, y), x, slip)  # aims at the true ball: no vision error
            band = lo <= res.stop_gap_m <= hi and res.outcome == "reached"
            ok, falls, touched = ok + band, falls + res.falls, touched + res.ball_touched
            gaps.append(res.stop_gap_m)
            print(f"| {d:.2f} | {y:+.2f} | {res.outcome} | {res.stop_gap_m:.3f} | "
                  f"{'yes' if band else 'NO'} | {len(res.strides)} | "
                  f"{'YES' if res.ball_touched else 'no'} | {res.ball_moved_m:.3f} | "
                  f"{res.wall_s:.2f} |")
        g = np.array(gaps)
        off = np.nanmax(np.abs(g - cfg.walk.band_centre_m))
        print(f"\nin band {ok}/20, falls {falls}, ball touched {touched}, gap mean "
              f"{np.nanmean(g):.3f} sd {np.nanstd(g):.3f} min {np.nanmin(g):.3f} "
              f"max {np.nanmax(g):.3f}, |gap - {cfg.walk.band_centre_m:.3f}| max {off:.3f}")


if __name__ == "__main__":
    main()
