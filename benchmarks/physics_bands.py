"""The thesis bands on the PyBullet backend over many seeds, beside the grid replica.

    python benchmarks/physics_bands.py [--seeds 10] [--strides 200] [--jobs 2]
        [--config configs/ablation_no_zmp.yaml] [--joints hip,knee,ankle]

For each joint and seed: learn then execute on physics, and the same on the grid. Prints the
episode-1 median, the mean over episodes 11..N, the execution range, the falls, the largest
gap between measured and commanded angle, and whether the physics records equal the grid's
(same states, actions and iteration counts).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from joblib import Parallel, delayed

from biped_cli.config import resolve
from biped_cli.errors import ModelError
from biped_cli.experiments.single import simulate


def one(joint: str, seed: int, strides: int, config: str | None) -> dict:
    """Both backends for one joint and seed."""
    out = {"joint": joint, "seed": seed}
    for backend in ("pybullet", "grid"):
        cfg = resolve(config, {"run": {"backend": backend, "seed": seed}})
        t0 = time.perf_counter()
        rec, table, _ = simulate(cfg, joint, "learning", strides)
        try:
            ex, _, _ = simulate(cfg, joint, "execution", strides, table)
            it = ex.episodes["iterations"]
            exec_range = (int(it.min()), int(it.max()))
        except ModelError:  # an execution start the robot cannot reach without falling
            exec_range = None
        out[backend] = {
            "first": int(rec.episodes["iterations"].iloc[0]),
            "later": float(rec.episodes["iterations"].iloc[10:].mean()),
            "exec": exec_range,
            "seconds": time.perf_counter() - t0,
            "key": rec.steps[["episode", "state", "next_state", "action"]].to_numpy(),
        }
        if backend == "pybullet":
            steps = rec.steps
            out["falls"] = int((~steps["stable"].astype(bool)).sum())
            out["moves"] = len(steps)
            out["gap_deg"] = float((steps["measured_deg"] - steps["commanded_deg"]).abs().max())
    out["same"] = np.array_equal(out["pybullet"].pop("key"), out["grid"].pop("key"))
    return out


def _exec_range(runs: list[dict]) -> str:
    ok = [x["exec"] for x in runs if x["exec"] is not None]
    text = f"{min(e[0] for e in ok)}-{max(e[1] for e in ok)}" if ok else "-"
    if len(ok) < len(runs):
        text += f" ({len(runs) - len(ok)} of {len(runs)} seeds: a start state falls)"
    return text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--strides", type=int, default=200)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--config", help="YAML layered over the defaults, e.g. an ablation")
    ap.add_argument("--joints", default="hip,knee,ankle")
    args = ap.parse_args()
    joints = args.joints.split(",")
    rows = Parallel(n_jobs=args.jobs)(
        delayed(one)(j, s, args.strides, args.config) for j in joints for s in range(args.seeds)
    )
    print(
        f"{args.seeds} seeds, {args.strides} strides, config {args.config or 'default'}; "
        "bands: episode-1 median 40-50, mean of episodes 11..N 21-26, execution 2-19"
    )
    for joint in joints:
        rs = [r for r in rows if r["joint"] == joint]
        for backend in ("pybullet", "grid"):
            b = [r[backend] for r in rs]
            print(
                f"{joint:5s} {backend:8s} episode-1 median {np.median([x['first'] for x in b]):.1f}"
                f"  later mean {min(x['later'] for x in b):.2f}-{max(x['later'] for x in b):.2f}"
                f"  execution {_exec_range(b)}"
                f"  median run {np.median([x['seconds'] for x in b]):.1f} s"
            )
        print(
            f"{joint:5s} falls {sum(r['falls'] for r in rs)} in "
            f"{sum(r['moves'] for r in rs)} moves, max |measured-commanded| "
            f"{max(r['gap_deg'] for r in rs):.3f} deg, physics records equal grid records in "
            f"{sum(r['same'] for r in rs)}/{len(rs)} seeds"
        )


if __name__ == "__main__":
    main()
