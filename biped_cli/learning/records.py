"""Step and episode records of a run: filled in memory by the runner, saved as CSV.

Every later output (workbooks, plots, the report) is rendered from these records. The timing
columns (``dt_s``, ``time_s``, ``total_time_s``) are wall-clock measurements, like the thesis's
tic/toc; everything else is a deterministic function of the seed and the configuration.

pandas is imported where a table is built or read, not with the module: a walk that follows
stored tables, and ``biped --help``, never load it.
"""

from __future__ import annotations

import errno
import io
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from biped_cli.errors import BipedError
from biped_cli.learning.columns import (
    EPISODES_CSV,
    PHYSICS_COLUMNS,
    QTABLES_CSV,
    STEP_COLUMNS,
    STEPS_CSV,
    TIMING_COLUMNS,
)

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "EPISODES_CSV", "QTABLES_CSV", "STEPS_CSV", "TIMING_COLUMNS", "DamagedRunError", "RunRecords",
    "StepLog", "read_capped",
]  # fmt: skip

#: The most bytes one records file may have: a run within the default run.max_records writes
#: well under a gigabyte, and a reader never holds more than this of a damaged file.
MAX_RECORD_BYTES = 1 << 30
EPISODE_NEEDS = ("episode", "iterations", "mean_random", "total_reward", "total_time_s")


class DamagedRunError(BipedError):
    """A run folder's file is missing, a symlink, not a regular file, oversized or garbage."""


def read_capped(path: Path, limit: int = MAX_RECORD_BYTES) -> bytes:
    """The bytes of ``path``, a regular file of at most ``limit`` bytes that is no symlink.

    Anything else (a symlink to /dev/zero, a FIFO, a file grown past the limit) is a
    DamagedRunError naming the file; the read never holds more than ``limit`` + 1 bytes.
    """
    path = Path(path)
    try:  # O_NONBLOCK: opening a FIFO must not wait for a writer
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError as exc:
        why = "a symlink (not followed)" if exc.errno == errno.ELOOP else exc.strerror
        raise DamagedRunError(f"{path}: {why}") from None
    with os.fdopen(fd, "rb") as f:
        info = os.fstat(f.fileno())
        if not stat.S_ISREG(info.st_mode):
            raise DamagedRunError(f"{path}: not a regular file")
        if info.st_size > limit:
            raise DamagedRunError(f"{path}: {info.st_size:,} bytes, over the {limit:,} limit")
        data = f.read(limit + 1)
    if len(data) > limit:
        raise DamagedRunError(f"{path}: over the {limit:,}-byte limit")
    return data


def _read_csv(path: Path, **kwargs) -> pd.DataFrame:
    """A bounded CSV read; garbage, empty or non-UTF-8 content is a DamagedRunError."""
    import pandas as pd

    data = read_capped(path)
    try:
        return pd.read_csv(io.BytesIO(data), **kwargs)
    except (ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DamagedRunError(f"{path}: not a records table ({why})") from None


def _numeric(df: pd.DataFrame, path: Path, columns) -> pd.DataFrame:
    """``df`` when ``columns`` are present and numeric, else a DamagedRunError."""
    from pandas.api.types import is_numeric_dtype

    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise DamagedRunError(f"{path}: no column {missing[0]!r}")
    bad = [c for c in columns if not is_numeric_dtype(df[c])]
    if bad:
        raise DamagedRunError(f"{path}: column {bad[0]!r} is not numeric")
    return df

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
        import pandas as pd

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
    import pandas as pd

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
        import pandas as pd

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
    # Every reader is bounded (read_capped) and checks the shape of what it read: a damaged
    # or tampered file is a DamagedRunError naming it, never a crash deep in the report.
    @staticmethod
    def read_episodes(folder: Path) -> pd.DataFrame:
        """A run folder's episode summaries (episodes 1..N in order)."""
        path = Path(folder) / EPISODES_CSV
        df = _numeric(_read_csv(path), path, EPISODE_NEEDS)
        figures = df[["iterations", "total_reward", "total_time_s"]].to_numpy(dtype=float)
        if not np.isfinite(figures).all():
            raise DamagedRunError(f"{path}: figures that are not finite numbers")
        if not np.array_equal(df["episode"].to_numpy(), np.arange(1, len(df) + 1)):
            raise DamagedRunError(f"{path}: episodes are not numbered 1..{len(df)}")
        return df

    @staticmethod
    def read_steps(folder: Path, columns: tuple[str, ...] | None = None) -> pd.DataFrame:
        """A run folder's transitions, optionally only ``columns`` (those it has)."""
        use = None if columns is None else (lambda c: c in columns)
        return _read_csv(Path(folder) / STEPS_CSV, usecols=use)

    @staticmethod
    def read_q(folder: Path) -> tuple[np.ndarray, np.ndarray]:
        """A run folder's Q table after each episode, (episodes, states, actions), and grid."""
        path = Path(folder) / QTABLES_CSV
        qdf = _read_csv(path)
        qcols = [c for c in qdf.columns if c.startswith("q_a")]
        _numeric(qdf, path, ("episode", "state", "state_deg", *qcols))
        if not np.isfinite(qdf[["episode", "state", *qcols]].to_numpy(dtype=float)).all():
            raise DamagedRunError(f"{path}: Q values that are not finite numbers")
        n_ep = int(qdf["episode"].max()) if len(qdf) else 0
        n_s = int(qdf["state"].max()) + 1 if len(qdf) else 0
        if not qcols or n_ep < 1 or n_s < 1 or len(qdf) != n_ep * n_s:
            raise DamagedRunError(f"{path}: not {n_ep} episodes x {n_s} states of Q values")
        q = qdf[qcols].to_numpy().reshape(n_ep, n_s, len(qcols))
        return q, qdf["state_deg"].to_numpy()[:n_s]
