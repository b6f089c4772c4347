"""Speed of the grid replica: prints figures for the README (a benchmark, not a test).

    python benchmarks/bench.py [--repeats 7]

* microseconds per learning step (the step loop of a 200-episode hip run, records included);
* seconds to write the three workbooks of a 200-stride run, and to draw its three plots;
* wall time and peak memory of `biped learn --joint hip --strides 200 --backend grid` as a
  whole process, and the size of what it writes.
Medians over repeats; the machine is noisy, so compare ratios, not single runs.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from measure import run_process

from biped_cli.config import resolve
from biped_cli.envs import make_env
from biped_cli.learning.records import StepLog
from biped_cli.learning.runner import Rngs, learn
from biped_cli.outputs.plots import write_plots
from biped_cli.outputs.workbooks import write_all


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    cfg = resolve(None, {"run": {"backend": "grid"}})

    # time the record building apart from the step loop by wrapping StepLog.to_records
    build: list[float] = []
    to_records = StepLog.to_records

    def timed(self):
        t0 = time.perf_counter()
        out = to_records(self)
        build.append(time.perf_counter() - t0)
        return out

    StepLog.to_records = timed
    loop, total, records = [], [], None
    for seed in range(args.repeats):
        env = make_env(cfg, "hip")
        t0 = time.perf_counter()
        res = learn(env, cfg, 200, Rngs.from_seed(seed, "bench"))
        el = time.perf_counter() - t0
        n = len(res.records.steps)
        total.append(el / n * 1e6)
        loop.append((el - build[-1]) / n * 1e6)
        records = res.records
    StepLog.to_records = to_records
    print(f"grid learning step loop: median {statistics.median(loop):.2f} us/step "
          f"(min {min(loop):.2f}); with record building {statistics.median(total):.2f} us/step "
          f"({n} steps in a 200-episode hip run)")

    wb, pl = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(max(3, args.repeats // 2)):
            t0 = time.perf_counter()
            write_all(records, Path(tmp), "hip", "learning", 200, cfg.task.actions)
            wb.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            write_plots(records, Path(tmp), "HIP learning, 200 strides")
            pl.append(time.perf_counter() - t0)
    print(f"three workbooks of a 200-stride run: median {statistics.median(wb):.2f} s")
    print(f"three plots of a 200-stride run:     median {statistics.median(pl):.2f} s")

    walls, peaks, sizes = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(max(3, args.repeats // 2)):
            out = Path(tmp) / str(i)
            wall, peak = run_process(["learn", "--joint", "hip", "--strides", "200",
                                      "--backend", "grid", "--results", str(out), "-q"])
            walls.append(wall)
            peaks.append(peak)
            sizes.append(sum(f.stat().st_size for f in out.rglob("*") if f.is_file()) / 1e6)
    print(f"`biped learn --joint hip --strides 200 --backend grid` whole process: "
          f"median {statistics.median(walls):.2f} s (min {min(walls):.2f}, max {max(walls):.2f}), "
          f"peak memory {statistics.median(peaks):.0f} MB, {statistics.median(sizes):.1f} MB "
          "written")

if __name__ == "__main__":
    main()
