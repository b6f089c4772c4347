"""The free walk (biped12, no guide), measured: positions, pushes, speed.

    python benchmarks/free_walk.py positions [--grid tune|report] [--seed S]
    python benchmarks/free_walk.py pushes [--impulse 5] [--walks 20]
    python benchmarks/free_walk.py push-limit [--impulses 5 7.5 10] [--first-seed 300]
    python benchmarks/free_walk.py speed
    python benchmarks/free_walk.py ablation [--impulse 5] [--walks 10]
    python benchmarks/free_walk.py seeds [--walks 20]

Every walk is the whole mission with vision (``locomotion.freemission.free_walk``: the
first look, the search turn when the ball is not in view, a look at every touchdown), the
robot's own noisy sensors, and no file output. The ``tune`` grid is the one the settings were
tuned on; ``report`` is a different grid of positions (the README's figures). Two walks run
at once (joblib), so wall times are under load 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import statistics
import time

import numpy as np
from joblib import Parallel, delayed

from biped_cli.config import resolve
from biped_cli.experiments.detection import load_reference
from biped_cli.locomotion.freemission import free_walk

RANGING = os.environ.get("BIPED_BENCH_RANGING", "camera")  # or depth: the idealised sensor


def grid(kind: str) -> list[tuple[float, float]]:
    """20 balls in view 0.7-4 m at bearings -45..45 deg, and 5 out of view at the start."""
    rng = np.random.default_rng({"tune": 11, "report": 22}[kind])
    dist = np.concatenate([rng.uniform(0.7, 1.0, 4), rng.uniform(1.0, 4.0, 16)])
    bearing = rng.uniform(-45.0, 45.0, 20)
    pts = [(d * math.cos(math.radians(b)), d * math.sin(math.radians(b)))
           for d, b in zip(dist, bearing)]
    for d, b in zip(rng.uniform(1.0, 2.5, 5), (80.0, -95.0, 135.0, -150.0, 180.0)):
        b += float(rng.uniform(-10.0, 10.0))
        pts.append((d * math.cos(math.radians(b)), d * math.sin(math.radians(b))))
    return [(round(x, 3), round(y, 3)) for x, y in pts]


def one(xy, seed: int, push: float | None, free: dict | None = None,
        physics: dict | None = None) -> dict:
    """One whole free walk (``free``: settings of the free: section); its figures."""
    config = resolve(None, {"run": {"seed": seed}, "walk": {"robot": "biped12"},
                            "free": free or {}, "vision": {"ranging": RANGING},
                            "physics": physics or {}})
    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, gif_fps=0.0))
    t0 = time.perf_counter()
    r = free_walk(config, xy, load_reference(config.vision), push)
    lands = [(s.end_s, s.foot_true) for s in r.strides if np.isfinite(s.end_s)]
    steady = float("nan")
    if len(lands) > 6:  # from the third touchdown to the third-last: walking, not starting
        (t1, f1), (t2, f2) = lands[2], lands[-3]
        steady = math.hypot(f2[0] - f1[0], f2[1] - f1[1]) / (t2 - t1)
    return {"xy": xy, "seed": seed, "outcome": r.outcome.value, "gap": r.stop_gap_m,
            "heading": r.heading_error_deg, "moved": r.ball_moved_m, "steps": len(r.strides),
            "sim_s": r.sim_s, "wall_s": time.perf_counter() - t0, "push": r.push,
            "turned": r.turned_deg, "reason": r.reason,
            "speed": r.distance_walked_m / max(r.sim_s, 1e-9), "steady_speed": steady}


def run_all(jobs, n_jobs: int) -> list[dict]:
    return Parallel(n_jobs=n_jobs)(delayed(one)(*j) for j in jobs)


def positions(args) -> None:
    out = run_all([(xy, args.seed, None, args.free) for xy in grid(args.grid)], args.jobs)
    print(f"grid {args.grid}, seed {args.seed}, ranging {RANGING}, load "
          f"{os.getloadavg()[0]:.1f}")
    print("| ball x, y (m) | distance | bearing | outcome | gap (m) | heading err (deg) | "
          "ball moved (m) | steps | turned (deg) | sim s | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in out:
        x, y = r["xy"]
        print(f"| {x:.2f}, {y:.2f} | {math.hypot(x, y):.2f} | "
              f"{math.degrees(math.atan2(y, x)):+.0f} | {r['outcome']} | {r['gap']:.3f} | "
              f"{r['heading']:+.1f} | {r['moved']:.3f} | {r['steps']} | {r['turned']:.0f} | "
              f"{r['sim_s']:.1f} | {r['wall_s']:.1f} |")
    ok = [r for r in out if r["outcome"] == "reached"]
    falls = sum(r["outcome"] == "fell" for r in out)
    gaps = [r["gap"] for r in ok]
    print(f"reached {len(ok)}/{len(out)}, falls {falls}, heading error <= 10 deg: "
          f"{sum(abs(r['heading']) <= 10 for r in ok)}/{len(ok)}, ball untouched "
          f"{sum(r['moved'] <= 0.01 for r in out)}/{len(out)}")
    if gaps:
        print(f"gap median {statistics.median(gaps):.3f} m, range {min(gaps):.3f}-"
              f"{max(gaps):.3f}; |heading| median "
              f"{statistics.median(abs(r['heading']) for r in ok):.1f} deg")


def pushes(args) -> None:
    out = run_all([((3.0, 0.0), 100 + k, args.impulse, args.free) for k in range(args.walks)],
                  args.jobs)
    ok = sum(r["outcome"] == "reached" for r in out)
    falls = sum(r["outcome"] == "fell" for r in out)
    print(f"{args.walks} walks to (3, 0) with a {args.impulse} N s push (time and direction "
          f"from the seed): reached {ok}, fell {falls}; load {os.getloadavg()[0]:.1f}")
    for r in out:
        if r["outcome"] != "reached":
            print(f"  seed {r['seed']}: {r['outcome']} ({r['reason']}), push {r['push']}")


def push_limit(args) -> None:
    print(f"each cell: of 10 walks to (3, 0) pushed in that direction at a time from the seed "
          f"(seeds {args.first_seed}-{args.first_seed + 9}), how many stayed up (no fall) / "
          f"reached the ball; load {os.getloadavg()[0]:.1f}")
    print("| impulse (N s) | forward | back | left | right |")
    print("|---|---|---|---|---|")
    for imp in args.impulses:
        row = []
        for deg in (0.0, 180.0, 90.0, -90.0):
            jobs = [((3.0, 0.0), args.first_seed + k, imp, deg, args.free) for k in range(10)]
            res = Parallel(n_jobs=args.jobs)(delayed(_directed)(*j) for j in jobs)
            row.append(f"{sum(r != 'fell' for r in res)} / {sum(r == 'reached' for r in res)}")
        print(f"| {imp} | " + " | ".join(row) + " |")


def seeds(args) -> None:
    out = run_all([((3.0, 0.0), 200 + k, None, args.free) for k in range(args.walks)],
                  args.jobs)
    odd = [(r["seed"], r["outcome"], round(r["gap"], 3)) for r in out if r["outcome"] != "reached"]
    print(f"{args.walks} seeds, no push, a ball at (3, 0): reached "
          f"{sum(r['outcome'] == 'reached' for r in out)}, fell "
          f"{sum(r['outcome'] == 'fell' for r in out)}; the others {odd}; load "
          f"{os.getloadavg()[0]:.1f}")


def _directed(xy, seed, impulse, deg, free=None) -> str:
    """A walk pushed in a given direction at a time drawn from the seed."""
    import biped_cli.locomotion.freemission as fm

    draw = fm.draw_push

    def fixed(seed_, imp, t0):
        p = draw(seed_, imp, t0)
        p["direction_deg"] = deg
        return p

    fm.draw_push = fixed
    try:
        return one(xy, seed, impulse, free)["outcome"]
    finally:
        fm.draw_push = draw


def speed(args) -> None:
    t0, c0 = time.perf_counter(), time.process_time()
    r = one((3.0 + 0.435, 0.0), 0, None, args.free)
    cpu = time.process_time() - c0
    print(f"straight walk to a ball 3.435 m ahead (3 m of walking): {r['outcome']}, "
          f"{r['steps']} steps, walking speed {r['steady_speed']:.3f} m/s (third to "
          f"third-last touchdown), mean {r['speed']:.3f} m/s over all {r['sim_s']:.1f} s "
          f"simulated (stand and settle included), {time.perf_counter() - t0:.2f} s wall "
          f"({cpu:.2f} s CPU: the wall time on an idle core) with a look at every touchdown, "
          f"load {os.getloadavg()[0]:.1f}")


ABLATIONS = {
    "the default (ankle levelling off)": {},
    "no CoM servo (com_p = com_d = 0)": {"com_p": 0.0, "com_d": 0.0},
    "no CoM velocity term (com_d = 0)": {"com_d": 0.0},
    "with ankle levelling (gain 1)": {"ankle_level_gain": 1.0},
    "no step adjustment": {"step_adjust_gain": 0.0},
    "no attitude filter (attitude_tau_s = 0)": {"attitude_tau_s": 0.0},
    "no re-planning blend": {"replan_blend": 0.0},
    "ideal sensors (no noise, no bias)": {"imu_noise_deg": 0.0, "imu_bias_deg": 0.0,
                                          "gyro_noise_deg_s": 0.0, "gyro_bias_deg_s": 0.0,
                                          "encoder_noise_deg": 0.0, "cop_noise_m": 0.0},
}


def ablation(args) -> None:
    print(f"each row: {args.walks} walks to (3, 0), a {args.impulse} N s push from the seed; "
          f"load {os.getloadavg()[0]:.1f}")
    print("| free walker | reached | fell | other | median gap (m) |")
    print("|---|---|---|---|---|")
    for name, free in ABLATIONS.items():
        out = run_all([((3.0, 0.0), 100 + k, args.impulse, free) for k in range(args.walks)],
                      args.jobs)
        ok = [r for r in out if r["outcome"] == "reached"]
        fell = sum(r["outcome"] == "fell" for r in out)
        gap = statistics.median(r["gap"] for r in ok) if ok else float("nan")
        print(f"| {name} | {len(ok)} | {fell} | {len(out) - len(ok) - fell} | {gap:.3f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("positions", "pushes", "push-limit", "speed", "ablation",
                                     "seeds"))
    ap.add_argument("--grid", choices=("tune", "report"), default="report")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--impulse", type=float, default=5.0)
    ap.add_argument("--impulses", type=float, nargs="+", default=[5.0, 7.5, 10.0])
    ap.add_argument("--walks", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=300,
                    help="push-limit: the first of its 10 seeds (tune on others than 300)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--free", nargs="*", default=[], metavar="KEY=VALUE",
                    help="free: settings for every walk (e.g. max_adjust_m=0.15)")
    args = ap.parse_args()
    args.free = {k: float(v) for k, v in (kv.split("=", 1) for kv in args.free)}
    {"positions": positions, "pushes": pushes, "push-limit": push_limit, "speed": speed,
     "ablation": ablation, "seeds": seeds}[args.what](args)


if __name__ == "__main__":
    main()
