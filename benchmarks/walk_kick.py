"""Walk and kick (``biped walk --kick``) at the walk study's 20 ball positions; print a row
per walk and the summary: reached, kick touched, robot up, how far the ball rolled.

Run from the checkout root: PYTHONPATH=. python benchmarks/walk_kick.py [--trajectory gait]
(about 10 s per walk; without PYTHONPATH a worktree runs the editable install's code)
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from biped_cli.config import resolve
from biped_cli.experiments.walk import WalkRequest, run_walk
from biped_cli.experiments.walkstudy import positions


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trajectory", default="tables")
    args = ap.parse_args()
    cfg = resolve(None, {"walk": {"robot": "thesis10", "kick": True,
                                  "trajectory": args.trajectory, "gif_fps": 0}})
    tmp = Path(tempfile.mkdtemp())
    print("| ball x (m) | y (m) | outcome | stop gap (m) | kick touched | fell | ball rolled (m) "
          "| still rolling |")
    print("|---|---|---|---|---|---|---|---|")
    rolls, touched, fell, reached = [], 0, 0, 0
    for xy in positions(cfg.vision.ball_radius_m):
        info = run_walk(cfg, WalkRequest(xy, tmp, tmp / "lookup.sqlite")).info
        k = info.get("kick")
        reached += info["outcome"] == "reached"
        if k is None:
            print(f"| {xy[0]:.2f} | {xy[1]:+.2f} | {info['outcome']} | – | – | – | – | – |")
            continue
        touched, fell = touched + k["touched"], fell + k["fell"]
        rolls.append(k["roll_m"])
        print(f"| {xy[0]:.2f} | {xy[1]:+.2f} | {info['outcome']} | {info['stop_gap_m']:.3f} | "
              f"{'yes' if k['touched'] else 'NO'} | {'YES' if k['fell'] else 'no'} | "
              f"{k['roll_m']:.2f} | {'yes' if not k['ball_still'] else 'no'} |")
    r = np.array(rolls)
    print(f"\nreached {reached}/20, kicks {len(r)}, touched {touched}, fell {fell}, ball rolled "
          f"min {r.min():.2f} median {np.median(r):.2f} max {r.max():.2f} m")


if __name__ == "__main__":
    main()
