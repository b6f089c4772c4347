"""The learned approach against the hand rule on held-out ball positions (issue 17).

    python benchmarks/approach.py [--episodes 60] [--jobs 2] [--seed 0] [--variant thesis]
                                  [--positions 20] [--out results/bench_approach.json]

For each ball position (``experiments.approachstudy.positions``, the approach study's: drawn
from a seed no setting was tuned on, 0.7-4 m, bearings -40..40 deg, four of them 0.7-1.0 m)
it walks, with vision and the robot's own noisy sensors:

* the **hand rule**: the whole free walk as ``biped walk --robot biped12 --approach rule``
  (``locomotion.freemission.free_walk``);
* the **learned approach**: the same walk to the hand-over, ``--episodes`` learning episodes
  of the thesis's Q-learning from there (``experiments.approach.run_phase``), then the walk's
  approach on the table's optimal actions (what ``biped walk`` does with an empty store).

It prints, per position and in total: reached, falls, ball untouched, the gap within +-0.05 m
of the aim, the learning time (wall, with the load), and which step lengths the learned
walk chose within 0.3 m of the aim, against what the hand rule's decision amounts to there
(``learning.approach.rule_action``), and how many of the table's visited states pick
another action than that rule. No file output except ``--out`` (JSON).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import time
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

from biped_cli.config import resolve
from biped_cli.experiments.approach import run_phase
from biped_cli.experiments.approachstudy import positions
from biped_cli.experiments.detection import load_reference
from biped_cli.learning.approach import ApproachTask, rule_action
from biped_cli.locomotion.approach import ApproachWorld
from biped_cli.locomotion.freemission import MOVED_M, free_walk

NEAR_M = 0.3  # decisions this close to the aim are "near the ball"


def _figures(r, aim: float) -> dict:
    return {"outcome": r.outcome.value, "gap_m": round(r.stop_gap_m, 4),
            "fell": r.falls > 0, "untouched": not r.ball_touched and r.ball_moved_m <= MOVED_M,
            "within_5cm": abs(r.stop_gap_m - aim) <= 0.05 and r.falls == 0}


def one(xy, seed: int, episodes: int, variant: str) -> dict:
    """The rule walk and the learned walk of one ball position; their figures."""
    config = resolve(None, {"run": {"seed": seed}, "walk": {"robot": "biped12"},
                            "agent": {"variant": variant}})
    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, gif_fps=0.0))
    aim, ref = config.free.stop_aim_m, load_reference(config.vision)
    task = ApproachTask(episodes=episodes)
    t0 = time.perf_counter()
    rule = free_walk(config, xy, ref)
    out = {"ball_xy_m": list(xy), "distance_m": round(math.hypot(*xy), 3),
           "rule": _figures(rule, aim), "rule_wall_s": round(time.perf_counter() - t0, 2)}
    with ApproachWorld(config, xy, ref, task) as world:
        if not world.handed_over:
            out["learned"] = _figures(world.prefix_result(), aim)
            out["learned"]["never_handed_over"] = True
            return out
        t1 = time.perf_counter()
        learned = run_phase(world, config, task, episodes, "learning")
        out["learning_wall_s"] = round(time.perf_counter() - t1, 2)
        out["load"] = round(os.getloadavg()[0], 2)
        ends = [e.ended for e in learned.episodes]
        out["learning_ended"] = {k: ends.count(k) for k in sorted(set(ends))}
        walk = run_phase(world, config, task, 1, "execution", learned.table).episodes[0]
    out["learned"] = _figures(walk.result, aim)
    out["learned_near"] = [[round(d.remaining_m, 3), task.label(d.action),
                            task.label(rule_action(task, d.remaining_m))]
                           for d in walk.decisions if d.remaining_m <= NEAR_M]
    q = learned.table.q
    seen = [s for s in range(task.n_states) if np.any(q[s] != 0)]
    centres = task.centres_m()
    out["table_states_seen"] = len(seen)
    out["table_differs_from_rule"] = sum(
        learned.table.optimal_action[s] != rule_action(task, float(centres[s])) for s in seen)
    return out


def _count(rows, side: str, key: str) -> int:
    return sum(bool(r[side][key]) for r in rows if side in r)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=ApproachTask().episodes)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--variant", default="thesis")
    ap.add_argument("--positions", type=int, default=20)
    ap.add_argument("--out", type=Path, default=None)
    a = ap.parse_args()
    pts = positions(a.positions)
    t0 = time.perf_counter()
    rows = []
    jobs = Parallel(n_jobs=a.jobs, return_as="generator_unordered")(
        delayed(one)(xy, a.seed, a.episodes, a.variant) for xy in pts)
    for r in jobs:  # each position as soon as it is done (and into --out's .jsonl)
        rows.append(r)
        if a.out:
            a.out.parent.mkdir(parents=True, exist_ok=True)
            with open(a.out.with_suffix(".jsonl"), "a", encoding="utf-8") as f:
                f.write(json.dumps(r) + "\n")
        x, y = r["ball_xy_m"]
        ru, le = r["rule"], r["learned"]
        print(f"ball {x:+.2f} {y:+.2f} ({r['distance_m']:.2f} m): rule {ru['outcome']:8s} gap "
              f"{ru['gap_m']:+.3f} | learned {le['outcome']:8s} gap {le['gap_m']:+.3f} "
              f"learning {r.get('learning_wall_s', float('nan')):.0f} s (load "
              f"{r.get('load', float('nan')):.1f}) {r.get('learning_ended', {})} near: "
              f"{r.get('learned_near', [])}; table differs from the rule in "
              f"{r.get('table_differs_from_rule', '-')}/{r.get('table_states_seen', '-')}",
              flush=True)
    n = len(rows)
    for side in ("rule", "learned"):
        print(f"{side:8s}: reached {sum(r[side]['outcome'] == 'reached' for r in rows)}/{n}, "
              f"falls {_count(rows, side, 'fell')}, untouched {_count(rows, side, 'untouched')}"
              f"/{n}, gap within 0.05 m of the aim {_count(rows, side, 'within_5cm')}/{n}")
    times = [r["learning_wall_s"] for r in rows if "learning_wall_s" in r]
    if times:
        print(f"learning: {a.episodes} episodes per scenario, wall median {np.median(times):.0f}"
              f" s, max {max(times):.0f} s ({a.jobs} at a time; load median "
              f"{np.median([r['load'] for r in rows if 'load' in r]):.1f}); whole benchmark "
              f"{time.perf_counter() - t0:.0f} s")
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(json.dumps({"episodes": a.episodes, "seed": a.seed, "rows": rows},
                                    indent=1))


if __name__ == "__main__":
    main()
