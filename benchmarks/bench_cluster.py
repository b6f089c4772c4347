"""Wall time of a grid sweep with loky and on a 2-node Ray cluster on this machine; Ray's cost.

python benchmarks/bench_cluster.py [--seeds 2] [--jobs 2]

The cluster is the one the cluster test uses (tests/ray_cluster.py): a head with no CPUs for
tasks and one worker node with ``--jobs`` CPUs that cannot see the results folder, all on
127.0.0.1, so every task ships its run folders back to the driver. The per-task overhead is
the extra worker time Ray takes per task against loky with the same number of workers
(connecting, shipping the folders, writing them on the driver). Needs the cluster extra, root
and unshare. Prints figures; never asserts.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from ray_cluster import Cluster, env  # noqa: E402


def timed(results: Path, seeds: int, engine: list[str], environ: dict | None = None) -> float:
    """Seconds one `biped reproduce` of the thesis grid takes, end to end."""
    cmd = [sys.executable, "-m", "biped_cli", "reproduce", "--seeds", str(seeds), "--backend",
           "grid", "--study", "thesis", "--workbooks", "none", "--no-report", "-q",
           "--results", str(results), *engine]  # fmt: skip
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=environ or env(), stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--jobs", type=int, default=2, help="loky workers = worker-node CPUs")
    args = parser.parse_args()
    tasks = 3 * args.seeds  # one per (seed, joint)
    with tempfile.TemporaryDirectory() as tmp:
        hidden = Path(tmp) / "driver"
        hidden.mkdir()
        (hidden / "marker").touch()
        loky = timed(hidden / "loky", args.seeds, ["--engine", "loky", "--jobs", str(args.jobs)])
        print(f"loky, {args.jobs} workers: {loky:.1f} s ({tasks} tasks, {12 * tasks} runs)")
        scratch = Path(tempfile.mkdtemp(prefix="rb", dir="/tmp"))
        t0 = time.perf_counter()
        cluster = Cluster(hidden, scratch, cpus=args.jobs)
        try:
            cluster.wait_for_nodes(2)
            print(f"2-node Ray cluster up in {time.perf_counter() - t0:.1f} s (not counted)")
            engine = ["--engine", "ray", "--address", cluster.address]
            ray = timed(hidden / "ray", args.seeds, engine, cluster.env())
        finally:
            cluster.stop()
            shutil.rmtree(scratch, ignore_errors=True)
    print(f"Ray, 2 nodes ({args.jobs} worker CPUs): {ray:.1f} s")
    per_task = (ray - loky) * args.jobs / tasks
    print(f"Ray's overhead against loky: {ray - loky:+.1f} s, {per_task:+.2f} worker-s per task")


if __name__ == "__main__":
    main()
