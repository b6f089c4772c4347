"""Thesis bands over many seeds on the grid backend: prints the README's reproduction table.

    python benchmarks/bands.py [--seeds 50]
"""

from __future__ import annotations

import argparse

import numpy as np

from biped_cli.config import resolve
from biped_cli.experiments.single import simulate

GRID = {"run": {"backend": "grid"}}


def joint_bands(joint: str, seeds: int) -> str:
    """Episode-1 median and IQR, later-episode means, episode 200, execution range."""
    first, later, last, ex = [], [], set(), []
    for seed in range(seeds):
        cfg = resolve(None, {"run": {"backend": "grid", "seed": seed}})
        rec, table, _ = simulate(cfg, joint, "learning", 200)
        it = rec.episodes["iterations"].to_numpy()
        first.append(it[0])
        later.append(it[10:].mean())
        last.add(int(it[-1]))
        ex += simulate(cfg, joint, "execution", 200, table)[0].episodes["iterations"].tolist()
    q25, q75 = np.percentile(first, [25, 75])
    return (f"{joint:5s} episode-1 median {np.median(first):.1f} (IQR {q25:.1f}-{q75:.1f}); "
            f"mean of episodes 11..200 {min(later):.2f}-{max(later):.2f}; "
            f"episode 200 {sorted(last)}; execution {min(ex)}-{max(ex)}")


def case_bands(case: int, seeds: int) -> str:
    """Episodes of 100 that reach the goal, and episode-1 iterations, for a 9.1.1 case."""
    reach, first = [], []
    for seed in range(seeds):
        cfg = resolve(f"configs/case{case}.yaml", {"run": {"backend": "grid", "seed": seed}})
        ep = simulate(cfg, "hip", "learning", 100)[0].episodes
        reach.append(int(ep["reached_goal"].sum()))
        first.append(int(ep["iterations"].iloc[0]))
    return (f"case {case}: episodes of 100 reaching the goal median {np.median(reach):.0f} "
            f"(min {min(reach)}, max {max(reach)}); episode-1 iterations median "
            f"{np.median(first):.0f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=50)
    seeds = ap.parse_args().seeds
    for joint in ("hip", "knee", "ankle"):
        print(joint_bands(joint, seeds))
    for case in (1, 2, 3):
        print(case_bands(case, min(seeds, 20)))


if __name__ == "__main__":
    main()
