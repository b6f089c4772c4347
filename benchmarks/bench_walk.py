"""Wall time of one walk to a ball 3 m ahead (its centre) through the whole mission
(see, tables, walk, outputs), its split, and the walk against a bare PyBullet loop.

Run: python benchmarks/bench_walk.py

The first walk learns the tables, the second reuses them (the case the README times). During
the second, the time spent rendering (the side view for walk.gif, the torso camera's looks)
and detecting is summed by wrapping those calls in this process. The reference
(``walk_reference.py``) steps a bare guided loop on the same URDF for the same simulated time,
with no camera; the ratio is the second walk's loop (looks and frames included) over it.
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from walk_reference import bare_walk

from biped_cli.config import resolve
from biped_cli.experiments import walk as walk_mission
from biped_cli.experiments.walk import WalkRequest, run_walk
from biped_cli.sim import scene, walkworld
from biped_cli.sim.model import resolve_urdf
from biped_cli.vision import features

SPENT: dict[str, float] = defaultdict(float)
CPU: dict[str, float] = defaultdict(float)  # the same, process CPU seconds
CALLS: dict[str, int] = defaultdict(int)


def _timed(owner, name: str, label: str) -> None:
    inner = getattr(owner, name)

    def wrapper(*args, **kwargs):
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            return inner(*args, **kwargs)
        finally:
            SPENT[label] += time.perf_counter() - t0
            CPU[label] += time.process_time() - c0
            CALLS[label] += 1

    setattr(owner, name, wrapper)


def _children_cpu() -> float:
    """CPU seconds of this process's finished children: the walk's film crew."""
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def main() -> None:
    cfg = resolve(None, {"walk": {"robot": "thesis10"}})  # the guided thesis walk
    _timed(walkworld.WalkWorld, "render_side", "side view (walk.gif)")
    _timed(scene.SceneRenderer, "render", "camera render")
    _timed(features, "detect", "ball detection")
    _timed(walk_mission, "walk", "walk loop")  # the walk alone, looks and frames included
    tmp = Path(tempfile.mkdtemp())
    for label in ("first (learns the tables)", "again (reuses them)"):
        SPENT.clear()
        CPU.clear()
        CALLS.clear()
        t0, kids = time.perf_counter(), _children_cpu()
        out = run_walk(cfg, WalkRequest((3.0, 0.0), tmp, tmp / "lookup.sqlite"))
        wall, film_cpu = time.perf_counter() - t0, _children_cpu() - kids
        info, t = out.info, out.info["timings_s"]
        print(f"{label}: {wall:.2f} s wall; outcome {info['outcome']}, gap "
              f"{info['stop_gap_m']:.3f} m, {info['steps']} steps, phase {info['phase']}")
        print("  split: " + ", ".join(f"{k} {v:.2f}" for k, v in t.items()))
        print("  inside: " + ", ".join(f"{k} {SPENT[k]:.2f} s ({CALLS[k]} calls)" for k in SPENT
                                       if k != "walk loop"))
        print(f"  real-time factor of the walk: {t['simulated_s'] / t['walk_s']:.1f}")
        print(f"  the film's process (locomotion.film, its start-up included): {film_cpu:.2f} s "
              f"CPU; walk.gif waited {t['film_wait_s']:.2f} s for its frames once the other "
              "files were written (film_wait_s)")
    phys = cfg.physics
    c0 = time.process_time()
    bare, steps = bare_walk(resolve_urdf(phys.urdf), t["simulated_s"], phys.time_step_s,
                            phys.solver_iterations)
    bare_cpu = time.process_time() - c0
    print(f"bare PyBullet loop, same URDF, guide and {t['simulated_s']:.1f} simulated s "
          f"({steps} steps), no camera: {bare:.2f} s")
    seen = sum(v for k, v in SPENT.items() if k != "walk loop")
    seen_cpu = sum(v for k, v in CPU.items() if k != "walk loop")
    print(f"walk loop / bare loop: {t['walk_s'] / bare:.2f} (target <= 1.5); load average "
          f"{os.getloadavg()[0]:.2f} on 2 cores")
    print(f"  of which renders and detection / bare loop: {seen / bare:.2f}; the rest of the "
          f"walk loop (physics, controller, task, records) / bare loop: "
          f"{(t['walk_s'] - seen) / bare:.2f}")
    loop_cpu = CPU["walk loop"]
    print(f"process CPU: walk loop {loop_cpu:.2f} s, of it renders and detection "
          f"{seen_cpu:.2f} s, the rest {loop_cpu - seen_cpu:.2f} s; bare loop {bare_cpu:.2f} s "
          f"(walk loop / bare {loop_cpu / bare_cpu:.2f}, the rest / bare "
          f"{(loop_cpu - seen_cpu) / bare_cpu:.2f})")


if __name__ == "__main__":
    main()
