"""The approach study of ``biped reproduce --study approach`` (issue 17): the free walk's
approach to the ball learned by the thesis's Q-learning against the hand rule, on held-out
ball positions x seeds.

The positions are drawn from a seed no setting was tuned on (``HELD_OUT_SEED``): four at
0.7-1.0 m, the rest 1.0-4.0 m, bearings -40..40 deg; ``--walk-positions N`` takes the first N
(the near ones first, so a small study is cheap). One task per (seed, position): the free walk
with the hand rule's approach (``--approach rule``), then the same walk with the approach
learned from an empty store (``--approach learned``: the learning phase of
``--approach-episodes`` episodes, then the execution phase, the walk's own approach). Each task
owns its lookup store (``seed-NN/lookup-approach-x<X>-y<Y>.sqlite``), so the learned walk
always learns, and a rerun skips the walks whose folders are there. ``benchmarks/approach.py``
walks the same positions without writing folders.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from biped_cli.config import Config
from biped_cli.experiments.walkstudy import FREE, WalkSpec, _with
from biped_cli.learning.approach import ApproachTask

HELD_OUT_SEED = 1717  # the positions' seed: nothing was tuned on them
POSITIONS = 20
NEAR = 4  # positions at 0.7-1.0 m


def positions(n: int = POSITIONS) -> list[tuple[float, float]]:
    """``n`` held-out balls (world x, y in m): up to four at 0.7-1.0 m, the rest 1.0-4.0 m;
    bearings -40..40 deg. The first ``n`` of the 20 (the same draw whatever ``n``)."""
    rng = np.random.default_rng(HELD_OUT_SEED)
    dist = np.concatenate([rng.uniform(0.7, 1.0, NEAR), rng.uniform(1.0, 4.0, POSITIONS - NEAR)])
    bearing = rng.uniform(-40.0, 40.0, POSITIONS)
    return [(round(d * math.cos(math.radians(b)), 3), round(d * math.sin(math.radians(b)), 3))
            for d, b in zip(dist[:n], bearing[:n])]


def approach_tasks(seeded: list[tuple[Config, Path]], n_positions: int | None = None,
                   episodes: int | None = None) -> list[tuple[WalkSpec, ...]]:
    """One task per (seed, position) of ``seeded`` (each seed's config and its folder): the
    rule walk, then the learned one (``episodes`` learning episodes)."""
    episodes = episodes or ApproachTask().episodes
    tasks = []
    for config, where in seeded:
        config = _with(config, FREE)
        for x, y in positions(min(n_positions or POSITIONS, POSITIONS)):
            store = where / f"lookup-approach-x{x:.2f}-y{y:.2f}.sqlite"
            rule = WalkSpec(config, (x, y), where, store)
            tasks.append((rule, dataclasses.replace(rule, approach="learned",
                                                    approach_episodes=episodes)))
    return tasks
