"""The walk study of ``biped reproduce --study walk``: walks over ball positions x seeds x
trajectories, planned as sweep tasks (thesis 8.1 step 8, 10.1).

The grid: 20 gaps D from the leading toe (0.15 m ahead of the ankles) to the ball's surface,
evenly 0.8-3.0 m (the ball's centre rounded to the cm), laterals -0.1, -0.05, 0, +0.05,
+0.1 m in turn (the grid of ``benchmarks/walk_positions.py``, which aims at the true ball;
here the camera sees it).
Nearest first, so ``--walk-positions N`` takes the N nearest.

One task per (seed, position): the thesis robot's walk on the tables' gait, then the one on
the continuous gait (both ``walk.robot`` thesis10 on the sagittal guide: chapter 8 as the
thesis has it), then the free walk of biped12 beside them (beyond the thesis), whatever
``walk.robot`` the config names. Each task owns its lookup store
(``seed-NN/lookup-walk-x<X>-y<Y>.sqlite``), where the tables walk learns its segment tables
(grid backend, about half a second) or finds them. Folders:
``seed-NN/walk-<trajectory>-<guide>-x<X>-y<Y>-s<seed>-<hash>`` and the sighting's
``seed-NN/detect-ball-...``: seed, trajectory and position are in every name, so no two walks share
a folder. A walk whose folder exists is complete (it appears whole).

The free walk has no tables and no sighting folder (the free walker looks for itself) and is
named as ``biped walk --robot biped12`` names it. Both robots' walks go through the same
``experiments.walk.run_walk`` and are read back only from their run.json.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped_cli.config import Config, validate
from biped_cli.config.limits import check_walk_size
from biped_cli.experiments.runfolder import read_run
from biped_cli.experiments.scenario import detection_folder
from biped_cli.experiments.walk import WalkRequest, folder_name, run_walk
from biped_cli.learning.approach import ApproachTask

START_TOE_M = 0.15  # the sole reaches 0.15 m ahead of the ankles, which stand at x = 0
GAPS_M = tuple(float(d) for d in np.linspace(0.8, 3.0, 20))
LATERALS_M = (-0.1, -0.05, 0.0, 0.05, 0.1)
TRAJECTORIES = ("tables", "gait")
FREE = "free"  # the free walk's kind: biped12, no trajectory of tables or gait


def positions(ball_radius_m: float, n: int | None = None) -> tuple[tuple[float, float], ...]:
    """The study's ball centres (x, y) in world metres, nearest first; the first ``n``."""
    grid = tuple(
        (round(START_TOE_M + d + ball_radius_m, 2), LATERALS_M[k % len(LATERALS_M)])
        for k, d in enumerate(GAPS_M)
    )
    return grid if n is None else grid[:n]


@dataclass(frozen=True)
class WalkSpec:
    """One walk of a study: its config (seed, trajectory), the ball, its folder and store."""

    config: Config
    ball_xy: tuple[float, float]
    results: Path
    store: Path
    phase: str = "walk"
    approach: str = "rule"  # the free walk's approach: rule, or learned (the approach study)
    approach_episodes: int | None = None  # learning episodes of a learned approach

    @property
    def free(self) -> bool:
        """A free walk (biped12) rather than the thesis walk."""
        return self.config.walk.robot == "biped12"

    @property
    def folder(self) -> Path:
        """The walk's run folder (named as ``biped walk`` names it)."""
        if self.free and self.approach == "learned":
            from biped_cli.experiments.approachwalk import approach_folder

            return self.results / approach_folder(self.config, self.ball_xy,
                                                  self.approach_episodes or ApproachTask().episodes)
        if self.free:
            from biped_cli.experiments.freewalk import folder_name as free_name

            return self.results / free_name(self.config, self.ball_xy)
        return self.results / folder_name(self.config, self.ball_xy)

    @property
    def outputs(self) -> tuple[Path, ...]:
        """Every folder the walk writes: its run folder and (thesis walk) its sighting's."""
        if self.free:
            return (self.folder,)
        return self.folder, detection_folder(self.results, self.config.vision, self.ball_xy)

    def complete(self) -> bool:
        """True when the walk's folder is there (it is written whole, whatever the outcome)."""
        info = read_run(self.folder)
        return bool(info) and "outcome" in info

    def run(self, command: str) -> None:
        """Walk; an outcome other than reached is a result here, not an error."""
        req = WalkRequest(self.ball_xy, self.results, self.store, command or "biped reproduce",
                          approach=self.approach, approach_episodes=self.approach_episodes)
        run_walk(self.config, req)


def _with(config: Config, kind: str) -> Config:
    """The config of one kind of walk: a thesis trajectory on thesis10, or the free walk."""
    if kind == FREE:
        walk = dataclasses.replace(config.walk, robot="biped12", guide="auto", kick=False,
                                   trajectory="tables")
    else:
        walk = dataclasses.replace(config.walk, robot="thesis10", trajectory=kind)
    config = validate(dataclasses.replace(config, walk=walk))
    check_walk_size(config)  # before the sweep starts, as `biped walk` does before it walks
    return config


def walk_tasks(seeded: list[tuple[Config, Path]], n_positions: int | None = None,
               kinds: tuple[str, ...] = (*TRAJECTORIES, FREE)) -> list[tuple[WalkSpec, ...]]:
    """One task per (seed, position) of ``seeded`` (each seed's config and its folder): the
    thesis robot's walk on each trajectory of ``kinds``, and the free walk if it is one."""
    tasks = []
    for config, where in seeded:
        for x, y in positions(config.vision.ball_radius_m, n_positions):
            store = where / f"lookup-walk-x{x:.2f}-y{y:.2f}.sqlite"
            tasks.append(tuple(WalkSpec(_with(config, kind), (x, y), where, store)
                               for kind in kinds))
    return tasks
