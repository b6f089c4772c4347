"""The SQLite lookup store: round trip, keys, and refusal of files it does not own."""

import sqlite3

import numpy as np
import pytest

from biped_cli.errors import StoreError
from biped_cli.learning.lookup import from_learning
from biped_cli.learning.store import Key, LookupStore

KEY = Key("default", "hip", "left", "abc")


def table(scale=1.0):
    q = np.arange(42, dtype=float).reshape(21, 2) * scale
    return from_learning(q, {s: s + 1 for s in range(20)}, np.linspace(-45, 45, 21))


def test_round_trip(tmp_path):
    store = LookupStore(tmp_path / "s.sqlite")
    store.save(KEY, 200, table(), seed=1, run_dir="r")
    meta, t = store.find(KEY)
    np.testing.assert_array_equal(t.q, table().q)
    assert t.optimal_action == (1,) * 21
    assert t.next_state == tuple(range(1, 21)) + (-1,)
    assert meta["strides"] == 200 and meta["seed"] == 1


def test_keys_separate_tables(tmp_path):
    store = LookupStore(tmp_path / "s.sqlite")
    store.save(KEY, 25, table(1.0), 0, "a")
    store.save(KEY, 200, table(2.0), 0, "b")
    store.save(Key("ball_x1.0_y0.0", "hip", "left", "abc"), 25, table(3.0), 0, "c")
    assert store.find(KEY, 25)[1].q[1, 1] == 3.0
    assert store.find(KEY)[1].q[1, 1] == 6.0  # newest
    assert store.find(Key("default", "knee", "left", "abc")) is None
    store.save(KEY, 25, table(5.0), 0, "d")  # relearning replaces that table
    assert store.find(KEY, 25)[1].q[1, 1] == 15.0
    assert len(store.keys()) == 3


def test_state_rows_use_an_index(tmp_path):
    store = LookupStore(tmp_path / "s.sqlite")
    store.save(KEY, 25, table(), 0, "a")
    con = sqlite3.connect(tmp_path / "s.sqlite")
    plan = " ".join(
        str(r)
        for r in con.execute("EXPLAIN QUERY PLAN SELECT * FROM lookup_states WHERE table_id=1")
    )
    assert "PRIMARY KEY" in plan or "INDEX" in plan


def test_not_a_database_is_refused_and_kept(tmp_path):
    p = tmp_path / "s.sqlite"
    p.write_text("hello, I am a spreadsheet\n" * 100)
    before = p.read_bytes()
    with pytest.raises(StoreError, match="not a biped lookup store"):
        LookupStore(p).save(KEY, 25, table(), 0, "a")
    assert p.read_bytes() == before


def test_foreign_sqlite_is_refused(tmp_path):
    p = tmp_path / "s.sqlite"
    con = sqlite3.connect(p)
    con.execute("CREATE TABLE x (a)")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="not a biped lookup store"):
        LookupStore(p).find(KEY)


def test_newer_schema_is_refused(tmp_path):
    p = tmp_path / "s.sqlite"
    LookupStore(p).save(KEY, 25, table(), 0, "a")
    con = sqlite3.connect(p)
    con.execute("PRAGMA user_version = 99")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="schema version 99"):
        LookupStore(p).find(KEY)


def test_incomplete_table_is_refused(tmp_path):
    p = tmp_path / "s.sqlite"
    LookupStore(p).save(KEY, 25, table(), 0, "a")
    con = sqlite3.connect(p)
    con.execute("DELETE FROM lookup_states WHERE state = 7")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="incomplete"):
        LookupStore(p).find(KEY)


def test_a_table_per_seed_and_the_requested_seed_first(tmp_path):
    store = LookupStore(tmp_path / "s.sqlite")
    store.save(KEY, 25, table(1.0), 1, "a")
    store.save(KEY, 25, table(2.0), 2, "b")  # another seed no longer overwrites seed 1
    meta, t = store.find(KEY, 25, seed=1)
    assert meta["seed"] == 1 and meta["seed_matches"] and t.q[1, 1] == 3.0
    meta, t = store.find(KEY, 25, seed=7)  # none of seed 7: the newest, and it says so
    assert meta["seed"] == 2 and not meta["seed_matches"]
    assert len(store.keys()) == 2


def test_a_version_1_store_is_upgraded_in_place(tmp_path):
    path = tmp_path / "v1.sqlite"
    LookupStore(path).save(KEY, 25, table(1.0), 3, "a")
    with sqlite3.connect(path) as con:  # rebuild it as version 1 had it: no seed in the key
        con.execute("PRAGMA legacy_alter_table = ON")
        con.execute("ALTER TABLE lookup_tables RENAME TO t")
        con.execute("DROP INDEX lookup_key")
        sql = con.execute("SELECT sql FROM sqlite_master WHERE name='t'").fetchone()[0]
        con.execute(sql.replace("CREATE TABLE \"t\"", "CREATE TABLE lookup_tables")
                    .replace("CREATE TABLE t", "CREATE TABLE lookup_tables")
                    .replace("strides, seed)", "strides)"))
        con.execute("INSERT INTO lookup_tables SELECT * FROM t")
        con.execute("DROP TABLE t")
        con.execute("PRAGMA user_version = 1")
    meta, t = LookupStore(path).find(KEY, 25)
    assert meta["seed"] == 3 and t.q[1, 1] == 3.0
    LookupStore(path).save(KEY, 25, table(2.0), 4, "b")  # now keyed by seed
    assert len(LookupStore(path).keys()) == 2
    with sqlite3.connect(path) as con:
        assert con.execute("PRAGMA user_version").fetchone()[0] == 2


@pytest.mark.parametrize("sql, what", [
    ("UPDATE lookup_states SET optimal_action = 5 WHERE state = 3", "optimal action"),
    ("UPDATE lookup_states SET next_state = 40 WHERE state = 3", "next state"),
    ("UPDATE lookup_states SET q_json = '[1.0]' WHERE state = 3", "Q of shape"),
    ("UPDATE lookup_states SET q_json = '[1.0, \"x\"]' WHERE state = 3", "unreadable"),
    ("DELETE FROM lookup_states WHERE state = 3", "incomplete"),
])
def test_a_damaged_table_is_refused_with_a_word_to_relearn(tmp_path, sql, what):
    path = tmp_path / "s.sqlite"
    LookupStore(path).save(KEY, 25, table(), 0, "a")
    with sqlite3.connect(path) as con:
        con.execute(sql)
    with pytest.raises(StoreError, match=f"{what}.*relearn"):
        LookupStore(path).find(KEY)
