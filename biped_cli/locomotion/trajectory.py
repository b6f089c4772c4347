"""How the learned lookup tables become the strides the robot walks.

The thesis learns one task per joint — move from state 1 to state 21 of the joint's grid
(App. D, digest §4) — and says the biped then walks with the stored tables (8.1 steps 7-8,
9.3.3). It does not say how a table becomes a gait. This module is our mapping:

1. The gait cycle (digest §2 waypoints, period scaled to ``walk.period_s``) of each joint is
   split at its waypoints into monotone segments (hip -10 -> -7.5, -7.5 -> -15, ...).
2. Each segment is a learning task on that joint's thesis grid (hip and knee 4.5 deg, ankle
   3 deg): from the grid state nearest the segment's start angle to the one nearest its end
   angle. It is the thesis task on a shorter grid with the same step (``segment_config``);
   the thesis's own task, state 1 -> 21, is one such segment. A descending segment is the
   same task on a reversed grid. A segment whose ends snap to one state holds that state.
3. Tables are learned with the grid backend (the thesis's Q-learning, 9.3.2; for this robot
   the grid and physics records are identical, README "Physics") and kept in the lookup
   store under the walk's scenario, joint, leg and the segment task's fingerprint (9.3.1).
   When every table is there it is reused (execution phase, 9.4.3), else learned first.
4. Execution follows the stored next-stable-state chain of each segment's table (9.3.3)
   from its first state to its goal. The chain's grid angles, each given an equal share of
   the segment's time, are joined by a shape-preserving monotone cubic (PCHIP) into one
   periodic curve per joint and leg: that is what the robot tracks.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped_cli.config import Config, JointConfig
from biped_cli.config.grid import grid_deg
from biped_cli.errors import DamagedTableError
from biped_cli.learning.lookup import LookupTable
from biped_cli.learning.runner import Rngs, learn
from biped_cli.learning.store import Key, LookupStore
from biped_cli.locomotion.curves import PeriodicCubic, monotone_curve
from biped_cli.locomotion.gait import GaitPattern


@dataclass(frozen=True)
class Segment:
    """One monotone piece of a joint's cycle: its time span (s) and end states (0-based)."""

    joint: str
    start_s: float
    end_s: float
    start_state: int
    end_state: int

    @property
    def holds(self) -> bool:
        """Both ends snap to one grid state: nothing to learn, the state is held."""
        return self.start_state == self.end_state


def snap(grid: np.ndarray, angle_deg: float) -> int:
    """Index of the grid state nearest ``angle_deg`` (the grid's ends beyond its range)."""
    return int(np.argmin(np.abs(np.asarray(grid) - angle_deg)))


def joint_grid(config: Config, joint: str) -> np.ndarray:
    """The thesis grid of a joint (deg), ``linspace(start, goal, states)``."""
    j = config.joints[joint]
    return grid_deg(j.start_deg, j.goal_deg, j.states)


def segments(pattern: GaitPattern, joint: str, grid: np.ndarray) -> list[Segment]:
    """The cycle of ``joint`` split at its waypoints, each end snapped to ``grid``."""
    t = pattern.times_s
    w = pattern.waypoints_deg[joint]
    return [
        Segment(joint, t[k], t[k + 1], snap(grid, w[k]), snap(grid, w[k + 1]))
        for k in range(len(t) - 1)
    ]


def segment_config(config: Config, seg: Segment) -> Config:
    """The learning task of a segment: the thesis task on the segment's part of the grid.

    Its grid runs from the start state's angle to the end state's angle with as many states
    as lie between them, so the step is the thesis grid's; it is learned on the grid backend
    with the configured agent and task (goal: the grid's last state).
    """
    grid = joint_grid(config, seg.joint)
    j = config.joints[seg.joint]
    joint = JointConfig(
        float(grid[seg.start_state]), float(grid[seg.end_state]),
        abs(seg.end_state - seg.start_state) + 1, j.urdf_joint,
    )
    task = dataclasses.replace(config.task, goal=None, goal_shift=None)
    run = dataclasses.replace(config.run, backend="grid")
    return dataclasses.replace(config, run=run, task=task, joints={seg.joint: joint})


def segment_key(config: Config, seg: Segment, leg: str) -> Key:
    """Lookup-store key of a segment's table: the walk's scenario, joint, leg, task hash."""
    task = segment_config(config, seg)
    return Key(config.run.scenario, seg.joint, leg, task.fingerprint(seg.joint))


def chain(table: LookupTable) -> list[int]:
    """States execution visits from the first to the goal, following the stored chain.

    ``next_state`` is the next stable state learning saw; where it never left a state
    (-1), or the entry does not advance, execution moves one state on, as the thesis's
    stay limit forces (digest §4).
    """
    s, goal, path = 0, table.n_states - 1, [0]
    while s != goal:
        nxt = table.next_state[s]
        s = nxt if s < nxt <= goal else s + 1
        path.append(s)
    return path


@dataclass(frozen=True)
class Tables:
    """The tables of a walk by (leg, joint, segment index), and how they were obtained."""

    tables: dict[tuple[str, str, int], LookupTable]
    phase: str  # execution (all reused) or learning (some learned)
    learned: int
    reused: int
    seconds: float

    @property
    def hand_quantised(self) -> int:
        """How many tables' chains visit every state of their segment in order: the chain a
        hand would write down by quantising the segment to the grid, which no learning is
        needed for."""
        return sum(chain(t) == list(range(t.n_states)) for t in self.tables.values())


def _own_table(store: LookupStore, key: Key, strides: int,
               seed: int) -> tuple[dict, LookupTable] | None:
    """The stored table of this seed, or None: then it is learned (and stored). Another
    seed's table is never used (the walk of a seed must not depend on what ran before it),
    and a damaged one is learned again, which replaces it."""
    try:
        found = store.find(key, strides, seed)
    except DamagedTableError:
        return None
    return found if found is not None and found[0]["seed"] == seed else None


def obtain_tables(config: Config, pattern: GaitPattern, store_path: Path,
                  legs=("left", "right")) -> Tables:
    """Every segment table of both legs, learned with the walk's seed: reused from the store,
    or learned and stored."""
    store = LookupStore(store_path)
    t0 = time.perf_counter()
    out: dict[tuple[str, str, int], LookupTable] = {}
    learned = reused = 0
    strides = config.walk.table_strides
    for leg in legs:
        for joint in pattern.joints:
            for k, seg in enumerate(segments(pattern, joint, joint_grid(config, joint))):
                if seg.holds:
                    continue
                key = segment_key(config, seg, leg)
                found = _own_table(store, key, strides, config.run.seed)
                if found is None:
                    # the environments (and Gymnasium) only when a table is learned: a walk
                    # on stored tables never imports them
                    from biped_cli.envs import make_env

                    task = segment_config(config, seg)
                    env = make_env(task, joint, leg=leg)
                    rngs = Rngs.from_seed(config.run.seed, f"walk/{leg}/{joint}/{k}")
                    table = learn(env, task, strides, rngs).table
                    store.save(key, strides, table, config.run.seed, "walk")
                    learned += 1
                else:
                    table = found[1]
                    reused += 1
                out[(leg, joint, k)] = table
    phase = "learning" if learned else "execution"
    return Tables(out, phase, learned, reused, time.perf_counter() - t0)


def knots(segs: list[Segment], grid: np.ndarray,
          chains: dict[int, list[float]]) -> tuple[np.ndarray, np.ndarray]:
    """Knots (s, deg) of one joint's cycle: each segment's chain angles, equal time shares.

    ``chains[k]`` are the grid angles the k-th segment's table visits; a held segment
    keeps its state's angle over its whole time.
    """
    ts: list[float] = []
    vs: list[float] = []
    for k, seg in enumerate(segs):
        angles = chains.get(k) or [float(grid[seg.start_state])] * 2
        if len(angles) == 1:
            angles = angles * 2
        t = np.linspace(seg.start_s, seg.end_s, len(angles))
        first = 1 if ts else 0  # a segment's first knot is the previous segment's last
        ts.extend(float(x) for x in t[first:])
        vs.extend(float(a) for a in angles[first:])
    return np.array(ts), np.array(vs)


def table_curves(config: Config, pattern: GaitPattern,
                 tables: Tables) -> dict[str, dict[str, PeriodicCubic]]:
    """Per leg and joint, the periodic curve the robot tracks, built from the tables."""
    curves: dict[str, dict[str, PeriodicCubic]] = {}
    for leg in sorted({k[0] for k in tables.tables} or {"left", "right"}):
        curves[leg] = {}
        for joint in pattern.joints:
            grid = joint_grid(config, joint)
            segs = segments(pattern, joint, grid)
            chains = {
                k: [tables.tables[(leg, joint, k)].angles_deg[s]
                    for s in chain(tables.tables[(leg, joint, k)])]
                for k, seg in enumerate(segs) if not seg.holds
            }
            t, v = knots(segs, grid, chains)
            curves[leg][joint] = monotone_curve(t, v, pattern.period_s)
    return curves
