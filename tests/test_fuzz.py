"""Bad input to every subcommand: one line on stderr, a non-zero exit, nothing else touched.

Each case runs `biped ...` in-process from a fresh working folder holding the inputs (bad
configs, stores, images, a file where a folder belongs). After it: a non-zero exit, exactly one
line on stderr (C-level output included), no traceback, no file created or changed outside
the results folder, and inside it nothing half-written: no hidden temporary, and no folder
without its run.json.
"""

from __future__ import annotations

import hashlib
import os
import sqlite3
from pathlib import Path

import pytest

from biped_cli.assets import asset_path

HIP = ("--joint", "hip", "--strides", "3", "--backend", "grid")
DEEP = "a:\n" + "".join("  " * i + "  b:\n" for i in range(40)) + "  " * 41 + "  c: 1\n"

#: name -> text of a config file in the working folder
CONFIGS = {
    "not_yaml.yaml": "agent: [1, 2\n",
    "unknown_key.yaml": "agent:\n  alpha: 0.5\n  learning_rate: 3\n",
    "unknown_section.yaml": "robot:\n  legs: 2\n",
    "duplicate_key.yaml": "agent:\n  alpha: 0.5\n  alpha: 0.7\n",
    "deep.yaml": DEEP,
    "huge.yaml": "# " + "x" * 1_100_000 + "\n",
    "nan.yaml": "agent:\n  alpha: .nan\n",
    "inf.yaml": "agent:\n  gamma: .inf\n",
    "negative_seed.yaml": "run:\n  seed: -3\n",
    "list.yaml": "- run\n- agent\n",
    "text_number.yaml": "agent:\n  alpha: fast\n",
    "states.yaml": "joints:\n  hip:\n    states: 100000\n",
    "records.yaml": "run:\n  max_records: 10\n",
    "max_steps.yaml": "task:\n  max_steps: -1\n",
    "never_ends.yaml": "agent:\n  variant: standard\ntask:\n  stay_limit: null\n",
    "bad_scenario.yaml": "run:\n  scenario: ../../etc\n",
    "alias_bomb.yaml": "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a]\n"
                       "c: &c [*b, *b, *b, *b, *b, *b, *b]\nd: [*c, *c, *c, *c, *c, *c, *c]\n",
}


def _inputs(ws: Path) -> None:
    """The bad inputs every case may point at, in the working folder ``ws``."""
    for name, text in CONFIGS.items():
        (ws / name).write_text(text)
    (ws / "latin1.yaml").write_bytes(b"agent:\n  alpha: 0.5 \xe9\xff\n")
    (ws / "garbage.bin").write_bytes(bytes(range(256)) * 64)
    (ws / "empty.png").write_bytes(b"")
    (ws / "truncated.png").write_bytes(asset_path("ball_reference.png").read_bytes()[:300])
    (ws / "zero").symlink_to("/dev/zero")
    os.mkfifo(ws / "fifo")  # opening it for reading would wait for a writer forever
    (ws / "dangling").symlink_to(ws / "nowhere")
    (ws / "afile").write_text("a file where a folder belongs\n")
    (ws / "adir").mkdir()
    (ws / "corrupt.sqlite").write_bytes(b"SQLite format 3\x00" + bytes(range(256)) * 16)
    with sqlite3.connect(ws / "foreign.sqlite") as con:
        con.execute("CREATE TABLE customers (id INTEGER, name TEXT)")
    con.close()


# size: the catalogue of bad inputs, one line each, grouped by class
CASES = [
    # bad options
    ("learn", "--joint", "hip", "--bogus"),
    ("learn", "--joint", "hip", "--strides"),
    ("learn", "--strides", "3", "extra-argument"),
    ("execute", "--joint", "hip", "--strides", "3", "--table-strides"),
    ("detect", "--detector", "brief"),
    ("gait", "--colour", "red"),
    ("config", "unexpected"),
    ("reproduce", "--engine", "spark"),
    ("reproduce", "--study", "chapter10", "--backend", "grid"),
    ("reproduce", "--workbooks", "some", "--backend", "grid"),
    ("reproduce", "--address", "127.0.0.1:1", "--backend", "grid"),
    ("report", "--backend", "quantum"),
    ("walk", "--guide", "rails"),
    ("walk", "--trajectory", "teleport"),
    ("walk", "--ball", "1.0"),
    ("learn", "--joint", "hip", "--backend", "quantum"),
    ("learn", "--joint", "hip", "--strides", "3", "--scenario", "auto", "--ball", "1", "x"),
    # bad numbers: NaN, inf, negative, huge, non-numeric
    ("learn", "--joint", "hip", "--strides", "0"),
    ("learn", "--joint", "hip", "--strides", "-5"),
    ("learn", "--joint", "hip", "--strides", "three"),
    ("learn", "--joint", "hip", "--strides", "1e309"),
    ("learn", "--joint", "hip", "--strides", "99999999999999999999999"),
    ("learn", *HIP, "--seed", "-1"),
    ("learn", *HIP, "--seed", "99999999999999999999"),
    ("learn", *HIP, "--ball", "nan", "0"),
    ("learn", *HIP, "--rotation", "inf"),
    ("execute", *HIP, "--table-strides", "0"),
    ("execute", *HIP, "--seed", "nan"),
    ("detect", "--ball", "nan", "0"),
    ("detect", "--ball", "-inf", "0"),
    ("detect", "--rotation", "nan"),
    ("detect", "--camera-height", "-1", "--camera-pitch", "10"),
    ("detect", "--camera-height", "nan", "--camera-pitch", "10"),
    ("reproduce", "--seeds", "0", "--backend", "grid"),
    ("reproduce", "--jobs", "0", "--backend", "grid"),
    ("reproduce", "--seeds", "nan", "--backend", "grid"),
    ("reproduce", "--forgetting-seeds", "-2", "--backend", "grid"),
    ("walk", "--ball", "inf", "0"),
    ("walk", "--ball", "1.0", "nan"),
    ("walk", "--seed", "-4"),
    # bad names
    ("learn", "--joint", "elbow", "--strides", "3", "--backend", "grid"),
    ("learn", "--joint", "../hip", "--strides", "3", "--backend", "grid"),
    ("learn", *HIP, "--scenario", "../../escape"),
    ("learn", *HIP, "--scenario", ""),
    ("learn", *HIP, "--scenario", ".hidden"),
    ("execute", "--joint", "hip/knee", "--strides", "3", "--backend", "grid"),
    # configs: malformed, oversized, duplicate keys, deep, unknown keys, out of range
    *[("learn", *HIP, "--config", name) for name in CONFIGS],
    ("learn", *HIP, "--config", "latin1.yaml"),
    ("learn", *HIP, "--config", "garbage.bin"),
    ("learn", *HIP, "--config", "missing.yaml"),
    ("learn", *HIP, "--config", "adir"),
    ("learn", *HIP, "--config", "zero"),
    ("learn", *HIP, "--config", "fifo"),
    ("config", "--config", "not_yaml.yaml"),
    ("config", "--config", "deep.yaml"),
    ("config", "--config", "unknown_key.yaml"),
    ("config", "--config", "zero"),
    ("report", "--config", "duplicate_key.yaml"),
    ("reproduce", "--config", "huge.yaml", "--backend", "grid"),
    ("walk", "--config", "nan.yaml"),
    ("detect", "--config", "unknown_section.yaml"),
    ("execute", *HIP, "--config", "list.yaml"),
    # lookup stores: missing table, corrupt, foreign, not a file
    ("execute", *HIP),
    ("execute", *HIP, "--store", "corrupt.sqlite"),
    ("execute", *HIP, "--store", "foreign.sqlite"),
    ("learn", *HIP, "--store", "corrupt.sqlite"),
    ("learn", *HIP, "--store", "foreign.sqlite"),
    ("learn", *HIP, "--store", "garbage.bin"),
    ("learn", *HIP, "--store", "adir"),
    ("learn", *HIP, "--store", "zero"),
    ("learn", *HIP, "--store", "fifo"),
    ("learn", *HIP, "--results", "dangling"),
    ("walk", "--store", "corrupt.sqlite"),
    # images for detect --scene / --reference
    ("detect", "--scene", "garbage.bin", "--reference", "REF"),
    ("detect", "--scene", "empty.png", "--reference", "REF"),
    ("detect", "--scene", "truncated.png", "--reference", "REF"),
    ("detect", "--scene", "missing.png", "--reference", "REF"),
    ("detect", "--scene", "adir", "--reference", "REF"),
    ("detect", "--scene", "zero", "--reference", "REF"),
    ("detect", "--scene", "fifo", "--reference", "REF"),
    ("detect", "--scene", "dangling", "--reference", "REF"),
    ("detect", "--scene", "REF", "--reference", "garbage.bin"),
    ("detect", "--scene", "REF", "--reference", "empty.png"),
    ("detect", "--scene", "REF", "--reference", "truncated.png"),
    # results (and other outputs) that cannot be written
    ("learn", *HIP, "--results", "afile"),
    ("learn", *HIP, "--results", "afile/below"),
    ("execute", *HIP, "--results", "afile"),
    ("detect", "--results", "afile"),
    ("reproduce", "--backend", "grid", "--results", "afile"),
    ("report", "--results", "afile"),
    ("report", "--results", "missing-folder"),
    ("report", "--results", "adir"),
    ("walk", "--results", "afile"),
    ("gait", "--out", "afile/gait.png"),
    ("gait", "--out", "adir"),
]


def _snapshot(root: Path) -> dict[str, tuple]:
    """Every entry below ``root``: its kind and, for a file, its size and content hash."""
    out = {}
    for path in sorted(root.rglob("*")):
        rel = str(path.relative_to(root))
        if path.is_symlink():
            out[rel] = ("link", os.readlink(path))
        elif path.is_dir():
            out[rel] = ("dir",)
        elif not path.is_file():  # the FIFO: reading it would wait
            out[rel] = ("other",)
        else:
            data = path.read_bytes()
            out[rel] = ("file", len(data), hashlib.sha256(data).hexdigest())
    return out


def test_there_are_enough_cases_for_every_command():
    commands = {case[0] for case in CASES}
    assert commands == {"learn", "execute", "detect", "gait", "config", "reproduce", "report",
                        "walk"}
    assert len(CASES) >= 60


@pytest.mark.parametrize("args", CASES, ids=[" ".join(c)[:60] for c in CASES])
def test_bad_input_is_one_line_and_touches_nothing(args, tmp_path, monkeypatch, capfd):
    from biped_cli.cli.main import main

    ws = tmp_path / "ws"
    ws.mkdir()
    _inputs(ws)
    monkeypatch.chdir(ws)  # default outputs (results/, gait.png) land here, nowhere else
    ref = str(asset_path("ball_reference.png"))
    args = [ref if a == "REF" else a for a in args]
    if "--results" not in args and args[0] not in ("gait", "config"):
        args += ["--results", "results"]
    before = _snapshot(ws)
    code = main(list(args))
    out, err = capfd.readouterr()
    assert code != 0, (out, err)
    assert "Traceback" not in err and "Traceback" not in out, err
    assert len(err.splitlines()) == 1, err
    after = _snapshot(ws)
    outside = {k for k in set(before) | set(after)
               if before.get(k) != after.get(k) and not k.startswith("results")}
    assert not outside, outside
    results = ws / "results"
    if results.is_dir():
        assert not [p for p in results.rglob(".*")], "hidden temporaries left behind"
        for folder in (p for p in results.rglob("*") if p.is_dir()):
            assert (folder / "run.json").is_file() or any(folder.glob("*/run.json")), folder
