"""Wall time of `biped reproduce --seeds 20 --backend grid` (report included) and of its rerun.

python benchmarks/bench_sweep.py [--seeds 20] [--jobs N] [--keep DIR]

Targets (issue 5, on a 2-core machine): the sweep with its report in <= 10 min, the rerun that
finds every run complete in <= 10 s. Prints figures; never asserts.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIPED = [sys.executable, "-m", "biped_cli"]


def timed(args: list[str]) -> float:
    """Seconds one `biped` command takes, end to end (interpreter start-up included)."""
    t0 = time.perf_counter()
    subprocess.run(BIPED + args, check=True)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("--keep", type=Path, default=None, help="results folder to keep")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        results = args.keep or Path(tmp) / "results"
        cmd = [
            "reproduce",
            "--seeds",
            str(args.seeds),
            "--backend",
            "grid",
            "--results",
            str(results),
            "-q",
        ]
        if args.jobs:
            cmd += ["--jobs", str(args.jobs)]
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(f"machine: {cores} cores, load average {load:.2f} at start")
        first = timed(cmd)
        runs = sum(1 for _ in results.glob("seed-*/*/run.json"))
        print(f"biped {' '.join(cmd)}: {first:.1f} s ({runs} runs + report; target <= 600 s)")
        again = timed(cmd)
        print(f"rerun, everything complete: {again:.1f} s (target <= 10 s)")


if __name__ == "__main__":
    main()
