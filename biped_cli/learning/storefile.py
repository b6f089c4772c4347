"""The lookup store's file: born whole, opened with a reason for every refusal.

A new store is built under a hidden temporary name (``.NAME.PID.*.tmp``, schema and marks in
one transaction) and linked into place without replacing anything, so a kill at any moment
leaves either no store or a complete empty one, never a half-born file that later runs
refuse. A half-born store an older biped left (our tables, no marks, no rows) is recognised
and re-created in one transaction. Opening tells three faults apart: the store is *busy*
(another process holds its lock; retry), it *cannot be opened* (permissions, path, a full or
read-only disk), or it is *not a store* (only then: move it away).
"""

from __future__ import annotations

import os
import sqlite3
import tempfile
from pathlib import Path

from biped_cli.errors import StoreBusyError, StoreError

SCHEMA_VERSION = 2  # 2: the seed is part of a table's key
APP_ID = 0x42495044  # "BIPD": marks the file as a biped store
BUSY_TIMEOUT_S = 30.0  # how long to wait for another process's lock before saying so

SCHEMA = """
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
_BUSY = ("SQLITE_BUSY", "SQLITE_LOCKED")
_CANNOT_OPEN = ("SQLITE_CANTOPEN", "SQLITE_READONLY", "SQLITE_PERM", "SQLITE_IOERR",
                "SQLITE_FULL", "SQLITE_AUTH", "SQLITE_NOLFS")


def holders(path: Path) -> list[str]:
    """``pid N (command)`` of every process with ``path`` open, as far as /proc shows them
    (Linux; another user's processes only to root), else an empty list."""
    try:
        target, procs = os.path.realpath(path), list(Path("/proc").iterdir())
    except OSError:
        return []
    found = []
    for proc in procs:
        if not proc.name.isdigit():
            continue
        try:
            if not any(os.path.realpath(fd) == target for fd in (proc / "fd").iterdir()):
                continue
            command = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(
                "utf-8", "replace").strip()
        except OSError:  # gone meanwhile, or not ours to look at
            continue
        name = "this process" if int(proc.name) == os.getpid() else command[:60]
        found.append(f"pid {proc.name} ({name})")
    return found


def refusal(path: Path, exc: sqlite3.Error, doing: str = "open",
            otherwise: StoreError | None = None) -> StoreError:
    """The one-line error for an SQLite failure on the store at ``path``, by its kind
    (``otherwise``, when given, for a fault of the file's content)."""
    name = getattr(exc, "sqlite_errorname", "") or ""
    if name.startswith(_BUSY):
        who = holders(path)
        held = f"held by {', '.join(who[:3])}" if who else "another learn, execute, walk or " \
            "sweep is writing it"
        return StoreBusyError(
            f"lookup store {path} is locked by another process (still busy after "
            f"{BUSY_TIMEOUT_S:g} s; {held}); retry when it has finished, or pass another "
            "--store"
        )
    if name.startswith(_CANNOT_OPEN):
        return StoreError(f"cannot {doing} lookup store {path}: {exc}; check the path, its "
                          "permissions and free disk space")
    return otherwise or StoreError(f"{path} is not a biped lookup store ({exc}); move it "
                                   "away or pass another --store")


def _init(con: sqlite3.Connection) -> None:
    """Our tables and marks, inside the caller's transaction."""
    for statement in SCHEMA.split(";"):
        if statement.strip():
            con.execute(statement)
    con.execute(f"PRAGMA application_id = {APP_ID}")
    con.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")


def _half_born(con: sqlite3.Connection) -> bool:
    """No marks, and nothing but (some of) our tables, empty: a birth cut short."""
    names = [r[0] for r in con.execute("SELECT name FROM sqlite_master")]
    if not all(n.startswith(("lookup_", "sqlite_autoindex_lookup_")) for n in names):
        return False
    tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    return all(con.execute(f"SELECT count(*) FROM {t}").fetchone()[0] == 0  # noqa: S608
               for t in tables & {"lookup_tables", "lookup_states"})


def _marks(con: sqlite3.Connection) -> tuple[int, int]:
    return (con.execute("PRAGMA application_id").fetchone()[0],
            con.execute("PRAGMA user_version").fetchone()[0])


def rebirth_if_half_born(con: sqlite3.Connection) -> None:
    """Re-create, in one transaction, a store without marks that holds only our empty tables
    (or nothing); a foreign database is left as it is (the caller refuses it)."""
    if _marks(con) != (0, 0):
        return
    level, con.isolation_level = con.isolation_level, None
    try:
        con.execute("BEGIN IMMEDIATE")  # re-checked under the lock: another may have done it
        if _marks(con) == (0, 0) and _half_born(con):
            for stmt in ("DROP TABLE IF EXISTS lookup_states", "DROP TABLE IF EXISTS lookup_tables",
                         "DROP INDEX IF EXISTS lookup_key"):
                con.execute(stmt)
            _init(con)
        con.execute("COMMIT")
    except BaseException:
        if con.in_transaction:
            con.execute("ROLLBACK")
        raise
    finally:
        con.isolation_level = level


def create(path: Path) -> None:
    """Bring a new, complete store into being at ``path`` (kept if another appeared first)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp",
                               dir=path.parent)
    os.close(fd)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600; a store is an ordinary file
    try:
        con = sqlite3.connect(tmp, isolation_level=None)
        try:
            con.execute("PRAGMA journal_mode = OFF")  # no journal file beside the temporary
            con.execute("BEGIN")
            _init(con)
            con.execute("COMMIT")
        finally:
            con.close()
        try:
            os.link(tmp, path)  # never replaces: a store another process made first is kept
        except FileExistsError:
            pass
        except OSError:  # a file system without hard links
            if not path.exists():
                os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
