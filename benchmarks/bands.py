"""Thesis bands over many seeds on the grid backend: prints the README's reproduction table.

python benchmarks/bands.py [--seeds 50]
"""

import argparse
import numpy as np
from biped_cli.config import resolve
from biped_cli.envs import make_env
from biped_cli.runner import Rngs, learn, execute

ap = argparse.ArgumentParser()
ap.add_argument("--seeds", type=int, default=50)
SEEDS = ap.parse_args().seeds
cfg = resolve(None, {"run": {"backend": "grid"}})
for joint in ("hip", "knee", "ankle"):
    e1 = []
    later = []
    ex = []
    e200 = []
    for seed in range(SEEDS):
        env = make_env(cfg, joint)
        r = learn(env, cfg, 200, Rngs.from_seed(seed, f"left/{joint}/learning"))
        it = r.records.episodes.iterations.to_numpy()
        e1.append(it[0])
        later.append(it[10:].mean())
        e200.append(it[-1])
        x = execute(
            env, cfg, r.table, 200, Rngs.from_seed(seed, f"left/{joint}/execution")
        ).episodes.iterations
        ex += list(x)
    print(
        joint,
        "ep1 median",
        np.median(e1),
        "IQR",
        np.percentile(e1, [25, 75]),
        "later mean median %.2f range %.2f-%.2f" % (np.median(later), min(later), max(later)),
        "ep200",
        sorted(set(e200)),
        "exec",
        min(ex),
        max(ex),
    )
for c in (1, 2, 3):
    cfgc = resolve(f"configs/case{c}.yaml", {"run": {"backend": "grid"}})
    reach = []
    first = []
    for seed in range(min(SEEDS, 20)):
        r = learn(
            make_env(cfgc, "hip"), cfgc, 100, Rngs.from_seed(seed, "left/hip/learning")
        ).records.episodes
        reach.append(r.reached_goal.sum())
        first.append(r.iterations[0])
    print(
        "case",
        c,
        "episodes reaching goal of 100 (median over 20 seeds)",
        np.median(reach),
        "min",
        min(reach),
        "max",
        max(reach),
        "ep1 median",
        np.median(first),
    )
