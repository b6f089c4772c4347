"""The lookup store: learned tables in an embedded SQLite database (thesis 9.3, digest §6).

The thesis keeps its lookup tables in Excel and reports that searching them slows execution as
they grow. Here a table is one row of ``lookup_tables`` keyed by (scenario, joint, leg,
fingerprint of the learning configuration, strides), with one indexed row per state in
``lookup_states``. A learning run writes its table in one transaction; a file that is not such a
database, or carries another schema version, is refused and left untouched.
"""

from __future__ import annotations

import json
import sqlite3
from contextlib import closing
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from biped_cli.errors import StoreError
from biped_cli.learning.lookup import LookupTable

SCHEMA_VERSION = 1
_APP_ID = 0x42495044  # "BIPD": marks the file as a biped store

_SCHEMA = """
CREATE TABLE lookup_tables (
    id INTEGER PRIMARY KEY,
    scenario TEXT NOT NULL, joint TEXT NOT NULL, leg TEXT NOT NULL,
    fingerprint TEXT NOT NULL, strides INTEGER NOT NULL,
    n_states INTEGER NOT NULL, n_actions INTEGER NOT NULL,
    seed INTEGER NOT NULL, run_dir TEXT NOT NULL, created TEXT NOT NULL,
    UNIQUE (scenario, joint, leg, fingerprint, strides)
);
CREATE INDEX lookup_key ON lookup_tables (scenario, joint, leg, fingerprint, created);
CREATE TABLE lookup_states (
    table_id INTEGER NOT NULL REFERENCES lookup_tables(id) ON DELETE CASCADE,
    state INTEGER NOT NULL, angle_deg REAL NOT NULL, q_json TEXT NOT NULL,
    optimal_action INTEGER NOT NULL, next_state INTEGER NOT NULL,
    PRIMARY KEY (table_id, state)
) WITHOUT ROWID;
"""


@dataclass(frozen=True)
class Key:
    """What identifies a stored table."""

    scenario: str
    joint: str
    leg: str
    fingerprint: str


class LookupStore:
    """Open (or create) a store file; every method is one short transaction."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def _connect(self, create: bool) -> sqlite3.Connection:
        if not self.path.exists():
            if not create:
                raise StoreError(f"lookup store {self.path} does not exist")
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise StoreError(
                    f"cannot create lookup store {self.path}: {exc.strerror}"
                ) from None
            fresh = True
        else:
            fresh = False
        try:
            con = sqlite3.connect(self.path, timeout=30)
            con.execute("PRAGMA foreign_keys = ON")
            app_id = con.execute("PRAGMA application_id").fetchone()[0]
            version = con.execute("PRAGMA user_version").fetchone()[0]
        except sqlite3.DatabaseError:
            raise StoreError(
                f"{self.path} is not a biped lookup store (not an SQLite database); "
                "move it away or pass another --store"
            ) from None
        if fresh or (app_id == 0 and version == 0 and not _has_tables(con)):
            with con:
                con.executescript(_SCHEMA)
                con.execute(f"PRAGMA application_id = {_APP_ID}")
                con.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
        elif app_id != _APP_ID:
            con.close()
            raise StoreError(
                f"{self.path} is an SQLite database but not a biped lookup store; "
                "move it away or pass another --store"
            )
        elif version != SCHEMA_VERSION:
            con.close()
            raise StoreError(
                f"lookup store {self.path} has schema version {version}, this biped reads "
                f"version {SCHEMA_VERSION}; upgrade biped or pass another --store"
            )
        return con

    def save(self, key: Key, strides: int, table: LookupTable, seed: int, run_dir: str) -> None:
        """Insert or replace the table for ``key`` and ``strides`` in one transaction."""
        created = datetime.now(timezone.utc).isoformat(timespec="microseconds")
        try:
            with closing(self._connect(create=True)) as con, con:
                con.execute(
                    "DELETE FROM lookup_tables WHERE scenario=? AND joint=? AND leg=? "
                    "AND fingerprint=? AND strides=?",
                    (key.scenario, key.joint, key.leg, key.fingerprint, strides),
                )
                cur = con.execute(
                    "INSERT INTO lookup_tables (scenario, joint, leg, fingerprint, strides, "
                    "n_states, n_actions, seed, run_dir, created) VALUES (?,?,?,?,?,?,?,?,?,?)",
                    (
                        key.scenario,
                        key.joint,
                        key.leg,
                        key.fingerprint,
                        strides,
                        table.n_states,
                        table.q.shape[1],
                        seed,
                        run_dir,
                        created,
                    ),
                )
                tid = cur.lastrowid
                con.executemany(
                    "INSERT INTO lookup_states VALUES (?,?,?,?,?,?)",
                    [
                        (
                            tid,
                            s,
                            table.angles_deg[s],
                            json.dumps(table.q[s].tolist()),
                            table.optimal_action[s],
                            table.next_state[s],
                        )
                        for s in range(table.n_states)
                    ],
                )
        except sqlite3.Error as exc:
            raise StoreError(f"cannot write lookup store {self.path}: {exc}") from None

    def find(self, key: Key, strides: int | None = None) -> tuple[dict, LookupTable] | None:
        """The table for ``key`` (learned with ``strides``, else the newest), or None."""
        if not self.path.exists():
            return None
        try:
            with closing(self._connect(create=False)) as con:
                sql = (
                    "SELECT id, strides, seed, run_dir, created, n_states FROM lookup_tables "
                    "WHERE scenario=? AND joint=? AND leg=? AND fingerprint=?"
                )
                args: list = [key.scenario, key.joint, key.leg, key.fingerprint]
                if strides is not None:
                    sql += " AND strides=?"
                    args.append(strides)
                row = con.execute(sql + " ORDER BY created DESC LIMIT 1", args).fetchone()
                if row is None:
                    return None
                tid, n_strides, seed, run_dir, created, n_states = row
                states = con.execute(
                    "SELECT state, angle_deg, q_json, optimal_action, next_state "
                    "FROM lookup_states WHERE table_id=? ORDER BY state",
                    (tid,),
                ).fetchall()
        except sqlite3.DatabaseError as exc:
            raise StoreError(
                f"lookup store {self.path} is corrupt ({exc}); relearn into a new store"
            ) from None
        if len(states) != n_states or [s[0] for s in states] != list(range(n_states)):
            raise StoreError(f"lookup store {self.path} holds an incomplete table; relearn it")
        try:
            q = np.array([json.loads(s[2]) for s in states], dtype=float)
        except (ValueError, TypeError):
            raise StoreError(
                f"lookup store {self.path} holds unreadable Q values; relearn it"
            ) from None
        table = LookupTable(
            q=q,
            optimal_action=tuple(int(s[3]) for s in states),
            next_state=tuple(int(s[4]) for s in states),
            angles_deg=tuple(float(s[1]) for s in states),
        )
        meta = {"strides": n_strides, "seed": seed, "run_dir": run_dir, "created": created}
        return meta, table

    def keys(self) -> list[dict]:
        """Every stored table's key and metadata (for listing)."""
        if not self.path.exists():
            return []
        with closing(self._connect(create=False)) as con:
            cur = con.execute(
                "SELECT scenario, joint, leg, fingerprint, strides, seed, run_dir, "
                "created FROM lookup_tables ORDER BY created"
            )
            names = [d[0] for d in cur.description]
            return [dict(zip(names, row)) for row in cur.fetchall()]


def _has_tables(con: sqlite3.Connection) -> bool:
    return con.execute("SELECT count(*) FROM sqlite_master").fetchone()[0] > 0
