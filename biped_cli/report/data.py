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
from biped_cli.experiments.forgetting import StudyDesign, study_config
from biped_cli.experiments.runfolder import RUN_JSON, read_run
from biped_cli.learning.records import RunRecords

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
        """The run's episodes.csv."""
        return RunRecords.read_episodes(self.folder)

    def q_tables(self) -> np.ndarray:
        """Q after each episode, (episodes, states, actions)."""
        return RunRecords.read_q(self.folder)[0]


def scan(results: Path) -> list[RunEntry]:
    """Every complete run folder below ``results`` (hidden and temporary folders skipped)."""
    found: dict[tuple, RunEntry] = {}
    for root, dirs, files in os.walk(results):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        if RUN_JSON not in files:
            continue
        dirs[:] = []  # a run folder holds no runs
        info = read_run(Path(root))
        if not info or info.get("status") != "complete" or "fingerprint" not in info:
            continue
        entry = RunEntry(
            folder=Path(root),
            joint=info["joint"],
            phase=info["phase"],
            strides=int(info["strides"]),
            seed=int(info["seed"]),
            fingerprint=info["fingerprint"],
            timings_s=info.get("timings_s", {}),
        )
        key = (entry.fingerprint, entry.joint, entry.phase, entry.strides, entry.seed)
        found.setdefault(key, entry)
    return list(found.values())


@dataclass
class ResultSet:
    """The runs a report is about, looked up by what they are."""

    config: Config
    design: StudyDesign
    runs: list[RunEntry]
    _cache: dict = field(default_factory=dict)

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
        """A run's episodes.csv, read once."""
        key = ("episodes", run.folder)
        if key not in self._cache:
            self._cache[key] = run.episodes()
        return self._cache[key]


def load(results: Path, config: Config, design: StudyDesign | None = None) -> ResultSet:
    """Index the complete runs under ``results`` for a report about ``config``."""
    return ResultSet(config, design or StudyDesign(), scan(Path(results)))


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
            dirs[:] = []
            info = read_run(Path(root))
            if info and info.get("status") == "complete" and info.get("backend"):
                found.add(info["backend"])
    return found.pop() if len(found) == 1 else None
