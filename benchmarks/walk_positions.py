"""Walk the guided thesis robot to the ball at 20 positions; print a row per walk and a summary.

Two modes, named in every table they print:

* ``--mode mission`` (the headline): the whole mission as ``biped walk`` runs it: the camera
  sees the ball, the tables of its scenario are learned, the walk re-localizes the ball at
  every touchdown, and the stop is scored against the simulation's truth. With
  ``--grid held-out`` (the default here) the positions are drawn from ``--seed`` over the
  walk's envelope, none within 1 cm of a position the calibrations used (the benchmark grid D
  shifted by 0, 0.03 and 0.057 m).
* ``--mode controller`` (a controller test): no camera; the controller aims at the true
  ball. The odometry slips and the stop's aim were calibrated this way on ``--grid
  benchmark --offset 0.03``.

``--off pitch,zmp,landing`` switches Table 5.1's terms off (torso-pitch balance, the ZMP
compensator, the landing-timing pause), one walk set per term: their effect, measured.

Run from the checkout root: PYTHONPATH=. python benchmarks/walk_positions.py [options]
(a few seconds per walk; without PYTHONPATH a worktree runs the editable install's code)
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from biped_cli.config import resolve
from biped_cli.errors import BipedError
from biped_cli.experiments.walk import WalkRequest, reference, run_walk
from biped_cli.locomotion.walking import walk

START_TOE_M = 0.15  # ankles at x = 0, the sole reaches 0.15 m ahead
BENCHMARK_D = np.linspace(0.8, 3.0, 20)  # toe to ball surface (m) of the calibration grids
CALIBRATION_OFFSETS = (0.0, 0.03, 0.057)
LATERALS = (-0.1, -0.05, 0.0, 0.05, 0.1)
#: Table 5.1's terms and the settings that switch each off
TERMS = {"pitch": {"pitch_p": 0.0}, "zmp": {"zmp_rad_per_m": 0.0},
         "landing": {"max_pause_s": 0.0}}


def grid(kind: str, radius: float, offset: float, seed: int, env) -> list[tuple[float, float]]:
    """Ball centres (x, y): the benchmark grid shifted by ``offset``, or a held-out draw."""
    if kind == "benchmark":
        return [(START_TOE_M + d + offset + radius, LATERALS[k % 5])
                for k, d in enumerate(BENCHMARK_D)]
    used = [START_TOE_M + d + o + radius for d in BENCHMARK_D for o in CALIBRATION_OFFSETS]
    rng, out = np.random.default_rng(seed), []
    while len(out) < 20:
        x = round(float(rng.uniform(env.min_range_m, env.max_range_m)), 2)
        if min(abs(x - u) for u in used) >= 0.01:
            out.append((x, round(float(rng.uniform(-0.1, 0.1)), 2)))
    return sorted(out)


EDGE_M = 0.002  # a ZMP this close to the soles' polygon edge: the foot is rolling on an edge


def margins(ticks: dict) -> float:
    """The share of walking ticks whose ZMP is within EDGE_M of the edge of the support
    polygon of the soles in contact (or outside it)."""
    walking = (ticks["stage"] == 1) & np.isfinite(ticks["zmp_margin_m"])
    return float(np.mean(ticks["zmp_margin_m"][walking] < EDGE_M)) if walking.any() else math.nan


def one(cfg, mode: str, xy, store: Path, out: Path) -> dict:
    """One walk: outcome, gap, touched, steps and the ZMP margin."""
    if mode == "controller":
        ref, slip, _ = reference(cfg, store)
        res = walk(cfg, ref, xy, xy[0], slip)  # aims at the true ball: no vision error
        return {"outcome": res.outcome, "gap": res.stop_gap_m, "touched": res.ball_touched,
                "falls": res.falls, "steps": sum(not s.fell for s in res.strides),
                "margin": margins(res.ticks), "wall": res.wall_s}
    t0 = time.perf_counter()
    try:
        info = run_walk(cfg, WalkRequest(xy, out, store)).info
    except BipedError as exc:  # refused before any walk
        return {"outcome": f"refused ({exc})", "gap": math.nan, "touched": False, "falls": 0,
                "steps": 0, "margin": math.nan, "wall": time.perf_counter() - t0}
    import pandas as pd

    folder = next(out.glob(f"walk-*-x{xy[0]:.2f}-y{xy[1]:.2f}-*"))
    ticks = pd.read_csv(folder / "ticks.csv")
    ticks = {"stage": (ticks["stage"] == "walk").astype(int).to_numpy(),
             "zmp_margin_m": ticks["zmp_margin_m"].to_numpy()}
    return {"outcome": info["outcome"], "gap": info.get("stop_gap_m", math.nan),
            "touched": info.get("ball_touched", False), "falls": info.get("falls", 0),
            "steps": info.get("steps", 0), "margin": margins(ticks),
            "wall": time.perf_counter() - t0}


def run_set(cfg, mode: str, positions, title: str) -> None:
    """Walk every position and print its table and summary."""
    tmp = Path(tempfile.mkdtemp())
    lo, hi = cfg.walk.stop_band_m
    print(f"\n### {title}\n")
    print("| ball x (m) | y (m) | outcome | gap (m) | in band | steps | touched | ZMP on an "
          "edge (% of walking) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows = []
    for x, y in positions:
        r = one(cfg, mode, (x, y), tmp / f"lookup-{x:.2f}-{y:+.2f}.sqlite", tmp)
        r["band"] = r["outcome"] == "reached" and lo <= r["gap"] <= hi
        rows.append(r)
        print(f"| {x:.2f} | {y:+.2f} | {r['outcome']} | {r['gap']:.3f} | "
              f"{'yes' if r['band'] else 'NO'} | {r['steps']} | "
              f"{'YES' if r['touched'] else 'no'} | {100 * r['margin']:.0f} | {r['wall']:.1f} |")
    g = np.array([r["gap"] for r in rows if r["band"]])
    stats = (f"gap mean {g.mean():.3f} sd {g.std():.3f} min {g.min():.3f} max {g.max():.3f}"
             if g.size else "no gap in the band")
    print(f"\nreached in band {len(g)}/{len(rows)}, falls {sum(r['falls'] for r in rows)}, "
          f"ball touched {sum(r['touched'] for r in rows)}; {stats} (of those in band); "
          f"ZMP within {1000 * EDGE_M:g} mm of the soles' polygon edge in a median "
          f"{100 * np.nanmedian([r['margin'] for r in rows]):.0f} % of the walking time")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("mission", "controller"), default="mission")
    parser.add_argument("--grid", choices=("held-out", "benchmark"), default=None,
                        help="default: held-out for the mission, benchmark for the controller")
    parser.add_argument("--seed", type=int, default=2026, help="draw of the held-out grid")
    parser.add_argument("--offset", type=float, default=0.0,
                        help="benchmark grid: shift every distance by this (m)")
    parser.add_argument("--aim", type=float, default=None,
                        help="the stop's aim (m), both trajectories: walk.stop_aim_m")
    parser.add_argument("--trajectory", choices=("tables", "gait", "both"), default="both")
    parser.add_argument("--positions", type=int, default=20,
                        help="walk N of the 20 positions, evenly spread over the grid")
    parser.add_argument("--off", default="",
                        help="comma list of Table 5.1 terms to measure off, one set each: "
                        + ", ".join(TERMS))
    args = parser.parse_args()
    kind = args.grid or ("held-out" if args.mode == "mission" else "benchmark")
    aims = {} if args.aim is None else {"stop_aim_m": {"tables": args.aim, "gait": args.aim}}
    walk = {**aims, "gif_fps": 0, "robot": "thesis10"}  # the guided thesis walk
    base = resolve(None, {"run": {"scenario": "bench"}, "walk": walk})
    positions = grid(kind, base.vision.ball_radius_m, args.offset, args.seed, base.walk)
    positions = [positions[int(k)] for k in np.linspace(0, 19, min(args.positions, 20))]
    what = ("the whole mission with vision" if args.mode == "mission" else
            "controller test: aims at the true ball, no vision")
    offs = [t for t in args.off.split(",") if t]
    for kind_t in ("tables", "gait") if args.trajectory == "both" else (args.trajectory,):
        for term in [None, *offs]:
            walk_cfg = {"trajectory": kind_t, **(TERMS[term] if term else {})}
            cfg = dataclasses.replace(base, walk=dataclasses.replace(base.walk, **walk_cfg))
            run_set(cfg, args.mode, positions,
                    f"{what}; grid {kind}{'' if kind == 'held-out' else f' + {args.offset}'}; "
                    f"trajectory {kind_t}; Table 5.1 terms: "
                    f"{'all on' if term is None else term + ' off'}")


if __name__ == "__main__":
    main()
