"""Wall time of one walk to a ball 3 m ahead (its centre) through the whole mission
(see, tables, walk, outputs), and its split.

Run: python benchmarks/bench_walk.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from biped_cli.config import resolve
from biped_cli.experiments.walk import WalkRequest, run_walk


def main() -> None:
    cfg = resolve(None)
    tmp = Path(tempfile.mkdtemp())
    for label in ("first (learns the tables)", "again (reuses them)"):
        t0 = time.perf_counter()
        out = run_walk(cfg, WalkRequest((3.0, 0.0), tmp, tmp / "lookup.sqlite"))
        wall = time.perf_counter() - t0
        info, t = out.info, out.info["timings_s"]
        print(f"{label}: {wall:.2f} s wall; outcome {info['outcome']}, gap "
              f"{info['stop_gap_m']:.3f} m, {info['strides']} strides, phase {info['phase']}")
        print("  split: " + ", ".join(f"{k} {v:.2f}" for k, v in t.items()))
        print(f"  real-time factor of the walk: {t['simulated_s'] / t['walk_s']:.1f}")


if __name__ == "__main__":
    main()
