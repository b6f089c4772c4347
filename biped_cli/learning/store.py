"""The lookup store: learned tables in an embedded SQLite database (thesis 9.3, digest §6).

The thesis keeps its lookup tables in Excel and reports that searching them slows execution as
they grow. Here a table is one row of ``lookup_tables`` keyed by (scenario, joint, leg,
fingerprint of the learning configuration, strides, seed), with one indexed row per state in
``lookup_states``. A learning run writes its table in one transaction, after its run folder has
landed; a file that is not such a database, or carries a newer schema, is refused and left
untouched (a version-1 store, keyed without the seed, is upgraded in place). A table is checked
when it is read: one that is out of range or the wrong shape is refused, with a word to relearn.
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

SCHEMA_VERSION = 2  # 2: the seed is part of a table's key
_APP_ID = 0x42495044  # "BIPD": marks the file as a biped store

_SCHEMA = """
CREATE TABLE lookup_tables (
    id INTEGER PRIMARY KEY,
    scenario TEXT NOT NULL, joint TEXT NOT NULL, leg TEXT NOT NULL,
    fingerprint TEXT NOT NULL, strides INTEGER NOT NULL,
    n_states INTEGER NOT NULL, n_actions INTEGER NOT NULL,
    seed INTEGER NOT NULL, run_dir TEXT NOT NULL, created TEXT NOT NULL,
    UNIQUE (scenario, joint, leg, fingerprint, strides, seed)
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
        elif not self.path.is_file():  # a folder, a device (/dev/zero), a FIFO
            raise StoreError(
                f"lookup store {self.path} is not a regular file; pass another --store"
            )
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
            try:
                with con:
                    con.executescript(_SCHEMA)
                    con.execute(f"PRAGMA application_id = {_APP_ID}")
                    con.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            except sqlite3.Error as exc:
                con.close()
                raise StoreError(f"cannot create lookup store {self.path}: {exc}") from None
        elif app_id != _APP_ID:
            con.close()
            raise StoreError(
                f"{self.path} is an SQLite database but not a biped lookup store; "
                "move it away or pass another --store"
            )
        elif version == 1:
            _upgrade_from_1(con)
        elif version != SCHEMA_VERSION:
            con.close()
            raise StoreError(
                f"lookup store {self.path} has schema version {version}, this biped reads "
                f"version {SCHEMA_VERSION}; upgrade biped or pass another --store"
            )
        return con

    def check(self) -> None:
        """Refuse, before a run starts, a store file that is not ours or of a newer schema
        (a missing store is fine: the first save creates it)."""
        if self.path.exists():
            self._connect(create=False).close()

    def save(self, key: Key, strides: int, table: LookupTable, seed: int, run_dir: str) -> None:
        """Insert or replace the table for ``key`` and ``strides`` in one transaction."""
        created = datetime.now(timezone.utc).isoformat(timespec="microseconds")
        try:
            with closing(self._connect(create=True)) as con, con:
                con.execute(
                    "DELETE FROM lookup_tables WHERE scenario=? AND joint=? AND leg=? "
                    "AND fingerprint=? AND strides=? AND seed=?",
                    (key.scenario, key.joint, key.leg, key.fingerprint, strides, seed),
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

    def find(self, key: Key, strides: int | None = None,
             seed: int | None = None) -> tuple[dict, LookupTable] | None:
        """The table for ``key``: learned with ``strides`` (else any), with ``seed`` when there
        is one (else the newest); None when there is none. ``meta["seed"]`` says which."""
        if not self.path.exists():
            return None
        try:
            with closing(self._connect(create=False)) as con:
                sql = (
                    "SELECT id, strides, seed, run_dir, created, n_states, n_actions "
                    "FROM lookup_tables "
                    "WHERE scenario=? AND joint=? AND leg=? AND fingerprint=?"
                )
                args: list = [key.scenario, key.joint, key.leg, key.fingerprint]
                if strides is not None:
                    sql += " AND strides=?"
                    args.append(strides)
                order = " ORDER BY (seed = ?) DESC, created DESC LIMIT 1"
                row = con.execute(sql + order, [*args, -1 if seed is None else seed]).fetchone()
                if row is None:
                    return None
                tid, n_strides, found_seed, run_dir, created, n_states, n_actions = row
                states = con.execute(
                    "SELECT state, angle_deg, q_json, optimal_action, next_state "
                    "FROM lookup_states WHERE table_id=? ORDER BY state",
                    (tid,),
                ).fetchall()
        except sqlite3.DatabaseError as exc:
            raise StoreError(
                f"lookup store {self.path} is corrupt ({exc}); relearn into a new store"
            ) from None
        table = _checked_table(states, n_states, n_actions, self.path)
        meta = {"strides": n_strides, "seed": found_seed, "run_dir": run_dir, "created": created,
                "seed_matches": seed is None or found_seed == seed}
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


def _checked_table(states: list, n_states: int, n_actions: int, path: Path) -> LookupTable:
    """A table read from the store, or a StoreError if any part is out of range."""
    relearn = f"lookup store {path} holds a damaged table"
    if not (1 <= n_states <= 100_000 and 1 <= n_actions <= 64):
        raise StoreError(f"{relearn} (size {n_states} x {n_actions}); relearn it")
    if len(states) != n_states or [s[0] for s in states] != list(range(n_states)):
        raise StoreError(f"lookup store {path} holds an incomplete table; relearn it")
    try:
        rows = [json.loads(s[2]) for s in states]
        if any(not isinstance(r, list) or len(r) != n_actions for r in rows):
            raise StoreError(f"{relearn} (Q of shape other than {n_states} x {n_actions}); "
                             "relearn it")
        q = np.array(rows, dtype=float)
        actions = [int(s[3]) for s in states]
        nexts = [int(s[4]) for s in states]
        angles = [float(s[1]) for s in states]
    except (ValueError, TypeError):
        raise StoreError(f"lookup store {path} holds unreadable values; relearn it") from None
    if not np.all(np.isfinite(q)):
        raise StoreError(f"{relearn} (Q values not finite); relearn it")
    if any(not 0 <= a < n_actions for a in actions):
        raise StoreError(f"{relearn} (an optimal action out of range); relearn it")
    if any(not -1 <= n < n_states for n in nexts) or not np.all(np.isfinite(angles)):
        raise StoreError(f"{relearn} (a next state out of range); relearn it")
    return LookupTable(q=q, optimal_action=tuple(actions), next_state=tuple(nexts),
                       angles_deg=tuple(angles))


def _upgrade_from_1(con: sqlite3.Connection) -> None:
    """Version 1 keyed tables without the seed: rebuild the table with the seed in its key."""
    con.execute("PRAGMA foreign_keys = OFF")
    con.execute("PRAGMA legacy_alter_table = ON")  # lookup_states keeps naming lookup_tables
    with con:
        con.execute("ALTER TABLE lookup_tables RENAME TO lookup_tables_v1")
        con.execute("DROP INDEX IF EXISTS lookup_key")
        for statement in _SCHEMA.split("CREATE TABLE lookup_states")[0].split(";"):
            if statement.strip():
                con.execute(statement)
        con.execute("INSERT INTO lookup_tables SELECT * FROM lookup_tables_v1")
        con.execute("DROP TABLE lookup_tables_v1")
        con.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
    con.execute("PRAGMA legacy_alter_table = OFF")
    con.execute("PRAGMA foreign_keys = ON")
