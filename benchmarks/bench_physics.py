"""Speed of the PyBullet backend: a script that prints figures, not a test.

    python benchmarks/bench_physics.py [--repeats 3] [--episodes 200]

Prints medians over the repeats of:
  * physics steps per second (the one-leg stance, raw stepSimulation),
  * milliseconds per learning transition (a grid sweep of the hip, one drive per step),
  * wall time of a hip learning run on pybullet (runner.learn, thesis agent),
  * the fraction of that run's wall time spent outside stepSimulation,
  * wall time and peak memory of `biped learn --joint hip` as a whole process.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from measure import run_process

import biped_cli.config as config_mod
from biped_cli.envs.physics import PyBulletJointEnv
from biped_cli.learning.runner import Rngs, learn
from biped_cli.sim.simulator import Simulator


class StepTimer:
    """Wraps Simulator.step to add up the wall time spent inside stepSimulation."""

    def __init__(self) -> None:
        self.inside_s = 0.0
        self.steps = 0
        self._orig = Simulator.step

    def __enter__(self) -> StepTimer:
        timer, orig = self, self._orig

        def step(sim: Simulator, n: int = 1) -> None:
            t0 = time.perf_counter()
            orig(sim, n)
            timer.inside_s += time.perf_counter() - t0
            timer.steps += n

        Simulator.step = step
        return self

    def __exit__(self, *exc) -> None:
        Simulator.step = self._orig


def steps_per_second(cfg, n: int = 2400) -> float:
    """Raw stepping speed of the balanced one-leg stance."""
    env = PyBulletJointEnv(cfg, "hip")
    try:
        t0 = time.perf_counter()
        env.sim.step(n)
        return n / (time.perf_counter() - t0)
    finally:
        env.close()


def ms_per_transition(cfg) -> float:
    """Mean wall time of one drive to the next grid index, over a full hip sweep."""
    env = PyBulletJointEnv(cfg, "hip")
    try:
        env.reset(seed=0)
        t0 = time.perf_counter()
        n = 0
        while True:
            _, _, done, _, _ = env.step(1)
            n += 1
            if done:
                break
        return 1000.0 * (time.perf_counter() - t0) / n
    finally:
        env.close()


def learning_run(cfg, episodes: int) -> tuple[float, float, int, int]:
    """Wall time (s), fraction outside stepSimulation, transitions and falls of one run."""
    with StepTimer() as timer:
        t0 = time.perf_counter()
        env = PyBulletJointEnv(cfg, "hip")
        try:
            result = learn(env, cfg, episodes, Rngs.from_seed(cfg.run.seed, "left/hip/learning"))
        finally:
            env.close()
        wall = time.perf_counter() - t0
    steps = result.records.steps
    falls = int((~steps["stable"].astype(bool)).sum()) if "stable" in steps.columns else -1
    return wall, 1.0 - timer.inside_s / wall, len(steps), falls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=200)
    args = parser.parse_args()
    cfg = config_mod.resolve(None)
    cfg = replace(cfg, run=replace(cfg.run, backend="pybullet"))

    sps = [steps_per_second(cfg) for _ in range(args.repeats)]
    print(f"physics steps per second:        {statistics.median(sps):9.0f}")
    mpt = [ms_per_transition(cfg) for _ in range(args.repeats)]
    print(f"ms per learning transition:      {statistics.median(mpt):9.2f}")
    runs = [learning_run(cfg, args.episodes) for _ in range(args.repeats)]
    wall = statistics.median(r[0] for r in runs)
    outside = statistics.median(r[1] for r in runs)
    print(f"{args.episodes}-episode hip run wall time: {wall:9.1f} s "
          f"(records: {runs[0][2]} steps, {runs[0][3]} falls)")
    print(f"time outside stepSimulation:     {100 * outside:9.1f} %")
    with tempfile.TemporaryDirectory() as tmp:
        cli = [run_process(["learn", "--joint", "hip", "--strides", str(args.episodes),
                            "--results", str(Path(tmp) / str(i)), "-q"])
               for i in range(args.repeats)]
    print(f"`biped learn --joint hip --strides {args.episodes}` whole process (pybullet, "
          f"workbooks and plots included): {statistics.median(c[0] for c in cli):.1f} s, "
          f"peak memory {statistics.median(c[1] for c in cli):.0f} MB")


if __name__ == "__main__":
    main()
