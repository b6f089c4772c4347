"""Wall time of one walk to a ball 3 m ahead (its centre) through the whole mission
(see, tables, walk, outputs), its split, and the walk against a bare PyBullet loop.

Run: PYTHONPATH=benchmarks python benchmarks/bench_walk.py [--repeats 5]

The first walk learns the tables, the others reuse them (the case the README times). During
each, the time spent rendering (the side view for walk.gif, the torso camera's looks)
and detecting is summed by wrapping those calls in this process. The reference
(``walk_reference.py``) steps a bare guided loop on the same URDF for the same simulated time,
with no camera; the ratio is a walk's loop (looks and frames included) over it. This host's
speed drifts by half within minutes, so the reused-table walk and the bare loop alternate
``--repeats`` times and the median of the pairs' ratios is the figure.

The second reference replays one walk's own motor commands (recorded once, in an untimed walk)
with raw PyBullet calls on a world built as the walk builds its own (``walk_reference.
replay_walk``): the same physics work as the walk, step for step (it ends where the walk
ended), with no controller, camera or records. Its stepSimulation time against the bare
loop's says whether the bare loop's physics is as costly as the walk's; the walk over the
replay is the project's own cost per physics step.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from walk_reference import bare_walk, replay_walk

from biped_cli.config import resolve
from biped_cli.experiments import walk as walk_mission
from biped_cli.experiments.walk import WalkRequest, run_walk
from biped_cli.locomotion.walking import motors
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


def _walk_once(cfg, tmp: Path, label: str) -> dict:
    """One whole mission to the ball 3 m ahead; prints its split, returns its timings (s)."""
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
    print(f"  the film's process (locomotion.film, its start-up included): {film_cpu:.2f} s "
          f"CPU; walk.gif waited {t['film_wait_s']:.2f} s for its frames once the other "
          "files were written (film_wait_s)")
    seen = sum(v for k, v in SPENT.items() if k != "walk loop")
    seen_cpu = sum(v for k, v in CPU.items() if k != "walk loop")
    return {"walk": t["walk_s"], "simulated": t["simulated_s"], "seen": seen,
            "cpu": CPU["walk loop"], "seen_cpu": seen_cpu}


def _bare_once(cfg, simulated_s: float) -> tuple[float, float, int]:
    """The bare loop of the same simulated length: (wall s, CPU s, physics steps)."""
    phys = cfg.physics
    c0 = time.process_time()
    wall, steps = bare_walk(resolve_urdf(phys.urdf), simulated_s, phys.time_step_s,
                            phys.solver_iterations)
    return wall, time.process_time() - c0, steps


def _record_commands(cfg, tmp: Path) -> tuple[list, float]:
    """One untimed walk's motor commands per physics step, and its torso's final x (m)."""
    inner_drive, inner_close = walkworld.WalkWorld.drive, walkworld.WalkWorld.close
    log, end = [], []

    def drive(self, angles, rates=None):
        log.append((dict(angles), dict(rates or {})))
        inner_drive(self, angles, rates)

    def close(self):
        end.append(self.torso_pose()[0][0])
        inner_close(self)

    walkworld.WalkWorld.drive, walkworld.WalkWorld.close = drive, close
    try:
        run_walk(cfg, WalkRequest((3.0, 0.0), tmp, tmp / "lookup.sqlite"))
    finally:
        walkworld.WalkWorld.drive, walkworld.WalkWorld.close = inner_drive, inner_close
    return log[1:], end[0]  # the first drive is the world's own, at construction


def _replay_once(cfg, commands: list) -> tuple[float, float, float]:
    """The walk's commands replayed on a world built as the walk's: (loop wall s, of it
    stepSimulation s, the torso's final x)."""
    with walkworld.WalkWorld(cfg.physics, motors(cfg), True) as w:
        w.add_ball(3.0, 0.0, cfg.vision.ball_radius_m, cfg.walk.ball_mass_kg)
        joints = {n: w.joint_index(n) for n in w.joint_names}
        m = w.motors
        wall, stepping, end = replay_walk(w._p, w._robot, w._plane, joints, w._effort,
                                          (m.position_gain, m.velocity_gain, m.max_speed_rad_s),
                                          commands)
    return wall, stepping, end[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5,
                        help="walk-and-bare pairs after the first walk, interleaved")
    repeats = parser.parse_args().repeats
    cfg = resolve(None, {"walk": {"robot": "thesis10"}})  # the guided thesis walk
    _timed(walkworld.WalkWorld, "render_side", "side view (walk.gif)")
    _timed(scene.SceneRenderer, "render", "camera render")
    _timed(features, "detect", "ball detection")
    _timed(walk_mission, "walk", "walk loop")  # the walk alone, looks and frames included
    tmp = Path(tempfile.mkdtemp())
    _walk_once(cfg, tmp, "first (learns the tables)")
    commands, walk_end_x = _record_commands(cfg, tmp)
    pairs, replays = [], []
    for i in range(repeats):
        walk = _walk_once(cfg, tmp, f"again {i + 1} (reuses them)")
        bare, bare_cpu, steps = _bare_once(cfg, walk["simulated"])
        pairs.append((walk, bare, bare_cpu))
        print(f"  bare PyBullet loop, same URDF, guide and {walk['simulated']:.1f} simulated s "
              f"({steps} steps), no camera: {bare:.2f} s wall, {bare_cpu:.2f} s CPU; walk loop "
              f"/ bare {walk['walk'] / bare:.2f} wall, {walk['cpu'] / bare_cpu:.2f} CPU")
        replay, stepping, end_x = _replay_once(cfg, commands)
        replays.append((replay, stepping, walk["walk"]))
        print(f"  raw replay of the walk's {len(commands)} commands: {replay:.2f} s wall (of it "
              f"stepSimulation {stepping:.2f} s); it ends with the torso at x {end_x:.4f} m, "
              f"the walk at {walk_end_x:.4f} m; walk loop / replay {walk['walk'] / replay:.2f}")
    med = statistics.median
    ratios = [w["walk"] / b for w, b, _ in pairs]
    cpu_ratios = [w["cpu"] / c for w, _, c in pairs]
    print(f"walk loop / bare loop, median of {repeats} interleaved pairs: {med(ratios):.2f} "
          f"wall (range {min(ratios):.2f}-{max(ratios):.2f}; target <= 1.5), "
          f"{med(cpu_ratios):.2f} CPU; load average {os.getloadavg()[0]:.2f} on 2 cores")
    print(f"  medians: walk loop {med(w['walk'] for w, _, _ in pairs):.2f} s wall "
          f"({med(w['cpu'] for w, _, _ in pairs):.2f} s CPU, of it renders and detection "
          f"{med(w['seen_cpu'] for w, _, _ in pairs):.2f} s), bare loop "
          f"{med(b for _, b, _ in pairs):.2f} s wall ({med(c for _, _, c in pairs):.2f} s CPU)")
    print(f"  renders and detection / bare loop: {med(w['seen'] / b for w, b, _ in pairs):.2f};"
          f" the rest of the walk loop (physics, controller, task, records) / bare loop: "
          f"{med((w['walk'] - w['seen']) / b for w, b, _ in pairs):.2f}")
    print(f"raw replay of the walk's commands / bare loop: "
          f"{med(r / b for (r, _, _), (_, b, _) in zip(replays, pairs)):.2f} (the same physics "
          f"as the walk's: stepSimulation {med(s for _, s, _ in replays):.2f} s of its "
          f"{med(r for r, _, _ in replays):.2f} s); walk loop / replay: "
          f"{med(w / r for r, _, w in replays):.2f}")


if __name__ == "__main__":
    main()
