"""Step and episode records of a run: filled in memory by the runner, saved as CSV.

Every later output (workbooks, plots, the report) is rendered from these records. The timing
columns (``dt_s``, ``time_s``, ``total_time_s``) are wall-clock measurements, like the thesis's
tic/toc; everything else is a deterministic function of the seed and the configuration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from biped_cli.learning.columns import (
    EPISODES_CSV,
    PHYSICS_COLUMNS,
    QTABLES_CSV,
    STEP_COLUMNS,
    STEPS_CSV,
    TIMING_COLUMNS,
)

__all__ = ["EPISODES_CSV", "QTABLES_CSV", "STEPS_CSV", "TIMING_COLUMNS", "RunRecords", "StepLog"]

@dataclass
class StepLog:
    """Rows appended by the step loop (one tuple per transition, including the goal one)."""

    grid_deg: np.ndarray
    actions: tuple[int, ...]
    rows: list[tuple] = field(default_factory=list)
    extras: dict[int, dict] = field(default_factory=dict)
    q_tables: list[np.ndarray] = field(default_factory=list)

    def add(
        self, head: tuple, counted: bool, epsilon: float, dt_s: float, goal: int, info: dict
    ) -> None:
        """Append one transition (``head`` = episode .. reward, as in STEP_COLUMNS); keep what
        a physics backend measured (``info["measure"]``) when it reports it."""
        self.rows.append((*head, counted, epsilon, dt_s, goal))
        measure = info.get("measure")
        if measure:
            self.extras[len(self.rows) - 1] = measure

    def to_records(self) -> RunRecords:
        """Tables of steps, episodes and per-episode Q snapshots."""
        steps = pd.DataFrame(self.rows, columns=list(STEP_COLUMNS))
        steps.insert(1, "step", steps.groupby("episode").cumcount() + 1)
        at = steps.columns.get_loc("action_index")
        steps.insert(at, "action", np.asarray(self.actions)[steps["action_index"].to_numpy()])
        steps["state_deg"] = self.grid_deg[steps["state"].to_numpy()]
        steps["next_state_deg"] = self.grid_deg[steps["next_state"].to_numpy()]
        steps["distance"] = steps["goal"] - steps["state"]
        steps["time_s"] = steps.groupby("episode")["dt_s"].cumsum()
        if self.extras:
            for col in PHYSICS_COLUMNS:
                steps[col] = [self.extras.get(i, {}).get(col, np.nan) for i in range(len(steps))]
        q = np.stack(self.q_tables) if self.q_tables else np.zeros((0, len(self.grid_deg), 1))
        return RunRecords(
            steps=steps,
            episodes=summarize(steps),
            q=q,
            grid_deg=np.asarray(self.grid_deg, dtype=float),
        )


def summarize(steps: pd.DataFrame) -> pd.DataFrame:
    """Per-episode figures of the Final/Graph workbooks, over counted steps (App. D)."""
    counted = steps[steps["counted"]]
    g = counted.groupby("episode")
    episodes = pd.DataFrame({"episode": sorted(steps["episode"].unique())}).set_index("episode")
    episodes["iterations"] = g.size()
    episodes["mean_random"] = g["random"].mean()
    episodes["total_reward"] = g["reward"].sum()
    episodes["total_time_s"] = g["dt_s"].sum()
    first = steps.groupby("episode").first()
    episodes["start_state"] = first["state"]
    at_goal = steps["next_state"] == steps["goal"]
    episodes["reached_goal"] = at_goal.groupby(steps["episode"]).any()
    episodes = episodes.fillna({"iterations": 0, "total_reward": 0.0, "total_time_s": 0.0})
    episodes["iterations"] = episodes["iterations"].astype(int)
    return episodes.reset_index()


@dataclass(frozen=True)
class RunRecords:
    """A run's records: steps, episode summaries, and the Q table after each episode."""

    steps: pd.DataFrame
    episodes: pd.DataFrame
    q: np.ndarray  # (episodes, states, actions)
    grid_deg: np.ndarray

    def save(self, folder: Path) -> None:
        """Write steps.csv, episodes.csv and q_tables.csv into ``folder``."""
        self.steps.to_csv(folder / STEPS_CSV, index=False)
        self.episodes.to_csv(folder / EPISODES_CSV, index=False)
        n_ep, n_s, n_a = self.q.shape
        q = pd.DataFrame(self.q.reshape(n_ep * n_s, n_a), columns=[f"q_a{a}" for a in range(n_a)])
        q.insert(0, "state_deg", np.tile(self.grid_deg, n_ep))
        q.insert(0, "state", np.tile(np.arange(n_s), n_ep))
        q.insert(0, "episode", np.repeat(np.arange(1, n_ep + 1), n_s))
        q.to_csv(folder / QTABLES_CSV, index=False)

    @classmethod
    def load(cls, folder: Path) -> RunRecords:
        """Read the records a run folder holds."""
        q, grid = cls.read_q(folder)
        return cls(steps=cls.read_steps(folder), episodes=cls.read_episodes(folder), q=q,
                   grid_deg=grid)

    # One reader per file, so the report can read only what it needs of thousands of runs.
    @staticmethod
    def read_episodes(folder: Path) -> pd.DataFrame:
        """A run folder's episode summaries."""
        return pd.read_csv(Path(folder) / EPISODES_CSV)

    @staticmethod
    def read_steps(folder: Path, columns: tuple[str, ...] | None = None) -> pd.DataFrame:
        """A run folder's transitions, optionally only ``columns`` (those it has)."""
        use = None if columns is None else (lambda c: c in columns)
        return pd.read_csv(Path(folder) / STEPS_CSV, usecols=use)

    @staticmethod
    def read_q(folder: Path) -> tuple[np.ndarray, np.ndarray]:
        """A run folder's Q table after each episode, (episodes, states, actions), and grid."""
        qdf = pd.read_csv(Path(folder) / QTABLES_CSV)
        qcols = [c for c in qdf.columns if c.startswith("q_a")]
        n_ep = int(qdf["episode"].max()) if len(qdf) else 0
        n_s = int(qdf["state"].max()) + 1 if len(qdf) else 0
        q = qdf[qcols].to_numpy().reshape(n_ep, n_s, len(qcols))
        return q, qdf["state_deg"].to_numpy()[:n_s]
