"""The lookup store: learned tables in an embedded SQLite database (thesis 9.3, digest §6).

The thesis keeps its lookup tables in Excel and reports that searching them slows execution as
they grow. Here a table is one row of ``lookup_tables`` keyed by (scenario, joint, leg,
fingerprint of the learning configuration, strides, seed), with one indexed row per state in
``lookup_states``. A learning run writes its table in one transaction, after its run folder has
landed; a file that is not such a database, or carries a newer schema, is refused and left
untouched (a version-1 store, keyed without the seed, is upgraded in place). A new store is
born whole, and a busy, unopenable or foreign file each get their own refusal (``storefile``).
A table is checked when it is read: one that is out of range or the wrong shape is refused
(``DamagedTableError``), with a word to relearn.
"""

from __future__ import annotations

import json
import sqlite3
from contextlib import closing
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from biped_cli.atomic import clean_leftovers
from biped_cli.errors import DamagedTableError, StoreError
from biped_cli.learning import storefile
from biped_cli.learning.lookup import LookupTable

SCHEMA_VERSION, _APP_ID, _SCHEMA = storefile.SCHEMA_VERSION, storefile.APP_ID, storefile.SCHEMA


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

    def _exists(self) -> bool:
        try:
            return self.path.exists()
        except OSError as exc:  # a path longer than the system allows, a loop of links
            raise StoreError(f"cannot open lookup store {self.path}: {exc.strerror}; "
                             "pass another --store") from None

    def _connect(self, create: bool) -> sqlite3.Connection:
        exists = self._exists()
        if exists and not self.path.is_file():  # a folder, a device (/dev/zero), a FIFO
            raise StoreError(
                f"lookup store {self.path} is not a regular file; pass another --store"
            )
        if create:  # a writer: what killed writers of this store left goes first
            clean_leftovers(self.path)
        if not exists:
            if not create:
                raise StoreError(f"lookup store {self.path} does not exist")
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                storefile.create(self.path)
            except OSError as exc:
                raise StoreError(
                    f"cannot create lookup store {self.path}: {exc.strerror}"
                ) from None
            except sqlite3.Error as exc:
                raise storefile.refusal(self.path, exc, "create") from None
        try:
            con = sqlite3.connect(self.path, timeout=storefile.BUSY_TIMEOUT_S)
            con.execute("PRAGMA foreign_keys = ON")
            storefile.rebirth_if_half_born(con)
            app_id = con.execute("PRAGMA application_id").fetchone()[0]
            version = con.execute("PRAGMA user_version").fetchone()[0]
        except sqlite3.Error as exc:
            raise storefile.refusal(self.path, exc) from None
        if app_id != _APP_ID:
            con.close()
            raise StoreError(
                f"{self.path} is an SQLite database but not a biped lookup store; "
                "move it away or pass another --store"
            )
        if version == 1:
            try:
                _upgrade_from_1(con)
            except sqlite3.Error as exc:
                con.close()
                raise storefile.refusal(self.path, exc, "upgrade") from None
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
        if self._exists():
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
            raise storefile.refusal(self.path, exc, "write") from None

    def find(self, key: Key, strides: int | None = None,
             seed: int | None = None) -> tuple[dict, LookupTable] | None:
        """The table for ``key``: learned with ``strides`` (else any), with ``seed`` when there
        is one (else the newest); None when there is none. ``meta["seed"]`` says which."""
        if not self._exists():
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
        except sqlite3.Error as exc:
            corrupt = StoreError(f"lookup store {self.path} is corrupt ({exc}); relearn into "
                                 "a new store")
            raise storefile.refusal(self.path, exc, "read", corrupt) from None
        table = _checked_table(states, n_states, n_actions, self.path)
        meta = {"strides": n_strides, "seed": found_seed, "run_dir": run_dir, "created": created,
                "seed_matches": seed is None or found_seed == seed}
        return meta, table

    def keys(self) -> list[dict]:
        """Every stored table's key and metadata (for listing)."""
        if not self._exists():
            return []
        try:
            with closing(self._connect(create=False)) as con:
                cur = con.execute(
                    "SELECT scenario, joint, leg, fingerprint, strides, seed, run_dir, "
                    "created FROM lookup_tables ORDER BY created"
                )
                names = [d[0] for d in cur.description]
                return [dict(zip(names, row)) for row in cur.fetchall()]
        except sqlite3.Error as exc:
            raise storefile.refusal(self.path, exc, "read") from None


def _checked_table(states: list, n_states: int, n_actions: int, path: Path) -> LookupTable:
    """A table read from the store, or a StoreError if any part is out of range."""
    relearn = f"lookup store {path} holds a damaged table"
    if not (1 <= n_states <= 100_000 and 1 <= n_actions <= 64):
        raise DamagedTableError(f"{relearn} (size {n_states} x {n_actions}); relearn it")
    if len(states) != n_states or [s[0] for s in states] != list(range(n_states)):
        raise DamagedTableError(f"lookup store {path} holds an incomplete table; relearn it")
    try:
        rows = [json.loads(s[2]) for s in states]
        if any(not isinstance(r, list) or len(r) != n_actions for r in rows):
            raise DamagedTableError(f"{relearn} (Q of shape other than {n_states} x {n_actions}); "
                             "relearn it")
        q = np.array(rows, dtype=float)
        actions = [int(s[3]) for s in states]
        nexts = [int(s[4]) for s in states]
        angles = [float(s[1]) for s in states]
    except (ValueError, TypeError):
        raise DamagedTableError(f"lookup store {path} holds unreadable values; "
                                "relearn it") from None
    if not np.all(np.isfinite(q)):
        raise DamagedTableError(f"{relearn} (Q values not finite); relearn it")
    if any(not 0 <= a < n_actions for a in actions):
        raise DamagedTableError(f"{relearn} (an optimal action out of range); relearn it")
    if any(not -1 <= n < n_states for n in nexts) or not np.all(np.isfinite(angles)):
        raise DamagedTableError(f"{relearn} (a next state out of range); relearn it")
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
