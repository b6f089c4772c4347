"""What `biped report` reads: the complete run folders under a results directory, indexed.

Runs are recognised by the fingerprint of the configuration that shaped them (recorded in
run.json), so the report needs no particular folder layout: the thesis grid is every run whose
fingerprint is the report config's, the forgetting study every run whose fingerprint is one of
the study's variant x scenario configs. Identical runs (same fingerprint, phase, strides and
seed, e.g. a `biped learn` run repeated by a sweep) count once.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from biped_cli.config import Config
from biped_cli.config.limits import MAX_STRIDES
from biped_cli.config.names import MAX_SEED
from biped_cli.experiments.forgetting import StudyDesign, study_config
from biped_cli.experiments.runfolder import RUN_JSON, load_run, read_run
from biped_cli.learning.records import EPISODES_CSV, QTABLES_CSV, DamagedRunError, RunRecords

BOOTSTRAP = 1000  # resamples of the seeds per band


@dataclass(frozen=True)
class RunEntry:
    """One complete run folder and what it is."""

    folder: Path
    joint: str
    phase: str
    strides: int
    seed: int
    fingerprint: str
    timings_s: dict

    def episodes(self) -> pd.DataFrame:
        """The run's episodes.csv (bounded, checked: DamagedRunError if damaged)."""
        return RunRecords.read_episodes(self.folder)

    def q_tables(self) -> np.ndarray:
        """Q after each episode, (episodes, states, actions)."""
        return RunRecords.read_q(self.folder)[0]


def _is_int(v: object) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _entry(folder: Path, info: dict) -> RunEntry:
    """The run a complete learning/execution run.json describes; DamagedRunError if its
    keys are missing or of the wrong type, or its episodes.csv is damaged or too short."""
    where = folder / RUN_JSON
    kinds = {"joint": str, "phase": str, "fingerprint": str, "strides": int, "seed": int}
    for key, kind in kinds.items():
        ok = _is_int(info.get(key)) if kind is int else isinstance(info.get(key), kind)
        if not ok:
            what = "an integer" if kind is int else "a string"
            raise DamagedRunError(f"{where}: {key!r} missing or not {what}")
    if not 1 <= info["strides"] <= MAX_STRIDES or info["phase"] not in ("learning", "execution"):
        raise DamagedRunError(f"{where}: phase or strides out of range")
    if not 0 <= info["seed"] <= MAX_SEED:
        raise DamagedRunError(f"{where}: 'seed' out of range (0..{MAX_SEED})")
    if not isinstance(info.get("timings_s", {}), dict):
        raise DamagedRunError(f"{where}: 'timings_s' is not an object")
    for name in (EPISODES_CSV, QTABLES_CSV):
        path = folder / name
        if path.is_symlink() or not path.is_file():
            raise DamagedRunError(f"{path}: missing, a symlink or not a regular file")
    return RunEntry(folder, info["joint"], info["phase"], info["strides"], info["seed"],
                    info["fingerprint"], info.get("timings_s", {}))


def scan(results: Path) -> tuple[list[RunEntry], dict, list[tuple[Path, str]]]:
    """Every complete run folder below ``results`` (hidden and temporary folders skipped),
    their episodes (read once, checked), and the damaged folders with what is wrong."""
    found: dict[tuple, RunEntry] = {}
    episodes: dict[Path, pd.DataFrame] = {}
    damaged: list[tuple[Path, str]] = []
    for root, dirs, files in os.walk(results):  # symlinked folders are not entered
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        if RUN_JSON not in files:
            continue
        folder = Path(root)
        if folder != Path(results):  # a run folder holds no runs; a stray results/run.json
            dirs[:] = []             # hides none
        try:
            info = load_run(folder)
            if info.get("status") != "complete" or "fingerprint" not in info:
                continue  # a detection or walk run, not a learning/execution run
            entry = _entry(folder, info)
            key = (entry.fingerprint, entry.joint, entry.phase, entry.strides, entry.seed)
            if key in found:
                continue
            eps = entry.episodes()
            if len(eps) != entry.strides:
                raise DamagedRunError(
                    f"{folder / EPISODES_CSV}: {len(eps)} episodes, not {entry.strides}"
                )
        except DamagedRunError as exc:
            damaged.append((folder, str(exc)))
            continue
        found[key], episodes[folder] = entry, eps
    return list(found.values()), episodes, damaged


@dataclass
class ResultSet:
    """The runs a report is about, looked up by what they are."""

    config: Config
    design: StudyDesign
    runs: list[RunEntry]
    damaged: list[tuple[Path, str]] = field(default_factory=list)
    _cache: dict = field(default_factory=dict)

    def skip(self, run: RunEntry, why: str) -> None:
        """Drop a run found damaged while reading it (its reason is kept for the report)."""
        if run in self.runs:
            self.runs.remove(run)
            self.damaged.append((run.folder, why))
            self._cache = {k: v for k, v in self._cache.items() if k[0] in ("episodes", "q")}

    def _fingerprints(self, joint: str, variant: str | None, scenario: str | None) -> str:
        cfg = (
            self.config
            if variant is None
            else study_config(self.config, self.design, variant, scenario)
        )
        return cfg.fingerprint(joint)

    def select(
        self,
        joint: str,
        phase: str,
        strides: int,
        variant: str | None = None,
        scenario: str | None = None,
    ) -> list[RunEntry]:
        """Runs of one cell, sorted by seed (variant None: the report config itself)."""
        fp = self._fingerprints(joint, variant, scenario)
        seeds = set(self.seeds()) if variant is None else None
        return sorted(
            (
                r
                for r in self.runs
                if r.fingerprint == fp
                and r.joint == joint
                and r.phase == phase
                and r.strides == strides
                and (seeds is None or r.seed in seeds)
            ),
            key=lambda r: r.seed,
        )

    def strides(self, joint: str, phase: str) -> list[int]:
        """Stride counts present for a joint and phase of the thesis grid."""
        fp = self.config.fingerprint(joint)
        return sorted(
            {
                r.strides
                for r in self.runs
                if r.fingerprint == fp and r.joint == joint and r.phase == phase
            }
        )

    def seeds(self) -> list[int]:
        """Seeds of the thesis grid.

        The forgetting study's thesis/static runs are grid runs too (same config); seeds that
        have only those are the study's, not the grid's, unless nothing else is there.
        """
        if "seeds" not in self._cache:
            fps = {self.config.fingerprint(j) for j in self.config.joints}
            grid = [r for r in self.runs if r.fingerprint in fps]
            shared = (self.design.joint, "learning", self.design.episodes)
            own = {r.seed for r in grid if (r.joint, r.phase, r.strides) != shared}
            self._cache["seeds"] = sorted(own or {r.seed for r in grid})
        return self._cache["seeds"]

    def matrix(
        self,
        joint: str,
        phase: str,
        strides: int,
        column: str,
        variant: str | None = None,
        scenario: str | None = None,
    ) -> np.ndarray:
        """(seeds, episodes) of one episodes.csv column for one cell; empty if no runs."""
        key = (joint, phase, strides, column, variant, scenario)
        if key not in self._cache:
            rows = [
                self.episodes_of(r)[column].to_numpy(dtype=float)
                for r in self.select(joint, phase, strides, variant, scenario)
            ]
            rows = [r for r in rows if len(r) == strides]
            self._cache[key] = np.vstack(rows) if rows else np.zeros((0, strides))
        return self._cache[key]

    def episodes_of(self, run: RunEntry) -> pd.DataFrame:
        """A run's episodes.csv, read once (when the runs were indexed)."""
        key = ("episodes", run.folder)
        if key not in self._cache:
            self._cache[key] = run.episodes()
        return self._cache[key]

    def q_of(self, run: RunEntry) -> np.ndarray | None:
        """A run's Q after each episode, or None (the run skipped) if q_tables.csv is damaged
        or not the shape of its config (episodes x states x actions); read once."""
        key = ("q", run.folder)
        if key in self._cache:
            return self._cache[key]
        try:
            q = run.q_tables()
        except DamagedRunError as exc:
            self.skip(run, str(exc))
            return None
        shape = (run.strides, self.config.joints[run.joint].states, len(self.config.task.actions))
        if q.shape != shape:
            self.skip(run, f"{run.folder / QTABLES_CSV}: shape {q.shape}, not {shape}")
            return None
        self._cache[key] = q
        return q


def load(results: Path, config: Config, design: StudyDesign | None = None) -> ResultSet:
    """Index the complete runs under ``results`` for a report about ``config``."""
    runs, episodes, damaged = scan(Path(results))
    cache = {("episodes", folder): eps for folder, eps in episodes.items()}
    return ResultSet(config, design or StudyDesign(), runs, damaged, cache)


@dataclass(frozen=True)
class Band:
    """Median over seeds and a 95 % band per column of a (seeds, n) matrix."""

    median: np.ndarray
    low: np.ndarray
    high: np.ndarray
    n: int


def bootstrap_band(values: np.ndarray, seed: int = 0, level: float = 0.95) -> Band:
    """Median per column and the percentile bootstrap interval of that median over seeds."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    n = values.shape[0]
    med = np.median(values, axis=0)
    if n < 2:
        return Band(med, med.copy(), med.copy(), n)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(BOOTSTRAP, n))
    boots = np.median(values[idx], axis=1)
    q = (1 - level) / 2
    lo, hi = np.quantile(boots, [q, 1 - q], axis=0)
    return Band(med, lo, hi, n)


def spread_band(values: np.ndarray, level: float = 0.95) -> Band:
    """Median and the central ``level`` range of the seeds themselves (where one run falls)."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    med = np.median(values, axis=0)
    q = (1 - level) / 2
    lo = np.quantile(values, q, axis=0, method="lower")
    hi = np.quantile(values, 1 - q, axis=0, method="higher")
    return Band(med, lo, hi, values.shape[0])


def backend_of_runs(results: Path) -> str | None:
    """The backend of the complete runs under ``results`` when they all used one, else None."""
    found = set()
    for root, dirs, files in os.walk(results):
        dirs[:] = [d for d in dirs if not d.startswith(".")]
        if RUN_JSON in files:
            if Path(root) != Path(results):
                dirs[:] = []
            info = read_run(Path(root))
            if info and info.get("status") == "complete" and info.get("backend"):
                found.add(info["backend"])
    return found.pop() if len(found) == 1 else None
