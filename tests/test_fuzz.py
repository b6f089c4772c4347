"""Bad input to every subcommand: one line on stderr, a non-zero exit, nothing else touched.

Each case runs `biped ...` in-process from a fresh working folder holding the inputs (bad
configs, stores, images, a file where a folder belongs). After it: the exit code the case names,
exactly one line on stderr (C-level output included) holding the case's message, no traceback,
no file created or changed outside the results folder, and inside it nothing half-written: no
hidden temporary, and no folder without its run.json. Input refused before any work (exit 2 or
3) leaves nothing at all in the results folder.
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


def _case(code: int, message: str, *args: str) -> tuple[tuple[str, ...], int, str]:
    """A bad input: ``biped ARGS`` must exit ``code`` with ``message`` in its one stderr line."""
    return args, code, message


BALL = ("--ball", "1.5", "0")  # a ball the walk could reach: the case is about the other input
UNPARSABLE_INT = "is not a valid int range"  # typer < 0.29 (pyproject): click's IntRange
NOT_FINITE = "must be finite numbers, got"
NOT_STORE = "is not a biped lookup store (file is not a database)"
NOT_FILE = "is not a regular file"

#: config file name -> the message its one stderr line must hold
CONFIG_ERRORS = {
    "not_yaml.yaml": "config file not_yaml.yaml is not valid YAML near line 2",
    "unknown_key.yaml": "unknown key agent.learning_rate (known: alpha,",
    "unknown_section.yaml": "unknown key robot (known: agent,",
    "duplicate_key.yaml": "not valid YAML near line 3: duplicate key 'alpha'",
    "deep.yaml": "not valid YAML near line 20: nested over 20 levels",
    "huge.yaml": "config file huge.yaml is over 1000 kB",
    "nan.yaml": "agent.alpha must be a finite number, got nan",
    "inf.yaml": "agent.gamma must be a finite number, got inf",
    "negative_seed.yaml": "run.seed must be in 0..9223372036853775807, got -3",
    "list.yaml": "config file list.yaml must hold a mapping of sections",
    "text_number.yaml": "agent.alpha must be a number, got 'fast'",
    "states.yaml": "joints.hip.states must be in 2..10000, got 100000",
    "records.yaml": "could record 1,674 rows (up to 536 moves an episode), over run.max_records",
    "max_steps.yaml": "task.max_steps must be >= 1 or null, got -1",
    "never_ends.yaml": "nothing ends an episode in this config",
    "bad_scenario.yaml": "run.scenario must be 1-64 letters, digits, '_', '-' or '.', starting",
    "alias_bomb.yaml": "unknown key a (known: agent,",
}

# size: the catalogue of bad inputs, one line each, grouped by class
CASES = [
    # bad options
    _case(2, "No such option: --bogus", "learn", "--joint", "hip", "--bogus"),
    # the option's value is missing, so the next option (--results) is read as it
    _case(2, "Invalid value for '--strides'", "learn", "--joint", "hip", "--strides"),
    _case(2, "unexpected extra argument(s) (extra-argument)",
          "learn", "--joint", "hip", "--strides", "3", "extra-argument"),
    _case(2, "Invalid value for '--table-strides'",
          "execute", "--joint", "hip", "--strides", "3", "--table-strides"),
    _case(2, "vision.detector is 'brief'; use one of orb, sift", "detect", "--detector", "brief"),
    _case(2, "No such option: --colour", "gait", "--colour", "red"),
    _case(2, "unexpected extra argument(s) (unexpected)", "config", "unexpected"),
    _case(2, "--engine must be one of loky, ray, got 'spark'", "reproduce", "--engine", "spark"),
    _case(2, "unknown study 'chapter10'; choose one of all, thesis, forgetting, walk, approach",
          "reproduce", "--study", "chapter10", "--backend", "grid"),
    _case(2, "--workbooks must be one of all, first, none, got 'some'",
          "reproduce", "--workbooks", "some", "--backend", "grid"),
    _case(2, "--address needs --engine ray",
          "reproduce", "--address", "127.0.0.1:1", "--backend", "grid"),
    _case(2, "run.backend must be one of grid, pybullet, got 'quantum'",
          "report", "--backend", "quantum"),
    _case(2, "walk.guide must be one of auto, sagittal, none, got 'rails'",
          "walk", "--robot", "thesis10", "--guide", "rails", *BALL),
    _case(2, "walk.trajectory must be tables or gait, got 'teleport'",
          "walk", "--robot", "thesis10", "--trajectory", "teleport", *BALL),
    # one number, then the next option (--results) where the second belongs
    _case(2, "Invalid value for '--ball'", "walk", "--robot", "thesis10", "--ball", "1.0"),
    _case(2, "run.backend must be one of grid, pybullet, got 'quantum'",
          "learn", "--joint", "hip", "--backend", "quantum"),
    _case(2, "Invalid value for '--ball'",
          "learn", "--joint", "hip", "--strides", "3", "--scenario", "auto", "--ball", "1", "x"),
    # bad numbers: NaN, inf, negative, huge, non-numeric
    _case(2, "'--strides' / '-n': 0 is not in the range x>=1",
          "learn", "--joint", "hip", "--strides", "0"),
    _case(2, "'--strides' / '-n': -5 is not in the range x>=1",
          "learn", "--joint", "hip", "--strides", "-5"),
    _case(2, UNPARSABLE_INT, "learn", "--joint", "hip", "--strides", "three"),
    _case(2, UNPARSABLE_INT, "learn", "--joint", "hip", "--strides", "1e309"),
    _case(2, "--strides 99999999999999999999999 is over the limit of 1000000",
          "learn", "--joint", "hip", "--strides", "99999999999999999999999"),
    _case(2, "'--seed': -1 is not in the range x>=0", "learn", *HIP, "--seed", "-1"),
    _case(2, "run.seed is out of range, got 99999999999999999999",
          "learn", *HIP, "--seed", "99999999999999999999"),
    _case(2, f"'--ball': {NOT_FINITE} (nan, 0.0)", "learn", *HIP, "--ball", "nan", "0"),
    _case(2, f"'--rotation': {NOT_FINITE} inf", "learn", *HIP, "--rotation", "inf"),
    _case(2, "'--table-strides': 0 is not in the range x>=1",
          "execute", *HIP, "--table-strides", "0"),
    _case(2, f"'--seed': 'nan' {UNPARSABLE_INT}", "execute", *HIP, "--seed", "nan"),
    _case(2, f"'--ball': {NOT_FINITE} (nan, 0.0)", "detect", "--ball", "nan", "0"),
    _case(2, f"'--ball': {NOT_FINITE} (-inf, 0.0)", "detect", "--ball", "-inf", "0"),
    _case(2, f"'--rotation': {NOT_FINITE} nan", "detect", "--rotation", "nan"),
    _case(2, "--camera-height must be > 0, got -1.0",
          "detect", "--camera-height", "-1", "--camera-pitch", "10"),
    _case(2, f"'--camera-height': {NOT_FINITE} nan",
          "detect", "--camera-height", "nan", "--camera-pitch", "10"),
    _case(2, "'--seeds': 0 is not in the range x>=1",
          "reproduce", "--seeds", "0", "--backend", "grid"),
    _case(2, "'--jobs': 0 is not in the range x>=1",
          "reproduce", "--jobs", "0", "--backend", "grid"),
    _case(2, f"'--seeds': 'nan' {UNPARSABLE_INT}",
          "reproduce", "--seeds", "nan", "--backend", "grid"),
    _case(2, "'--forgetting-seeds': -2 is not in the range x>=1",
          "reproduce", "--forgetting-seeds", "-2", "--backend", "grid"),
    _case(2, f"'--ball': {NOT_FINITE} (inf, 0.0)", "walk", "--robot", "thesis10",
          "--ball", "inf", "0"),
    _case(2, f"'--ball': {NOT_FINITE} (1.0, nan)", "walk", "--robot", "thesis10",
          "--ball", "1.0", "nan"),
    _case(2, "'--seed': -4 is not in the range x>=0",
          "walk", "--robot", "thesis10", "--seed", "-4", *BALL),
    # bad names
    _case(2, "unknown joint 'elbow'; choose one of hip, knee, ankle or all",
          "learn", "--joint", "elbow", "--strides", "3", "--backend", "grid"),
    _case(2, "unknown joint '../hip'",
          "learn", "--joint", "../hip", "--strides", "3", "--backend", "grid"),
    _case(2, "run.scenario must be 1-64 letters, digits, '_', '-' or '.', starting with a letter "
          "or digit, got '../../escape'", "learn", *HIP, "--scenario", "../../escape"),
    _case(2, "run.scenario must be 1-64 letters", "learn", *HIP, "--scenario", ""),
    _case(2, "got '.hidden'", "learn", *HIP, "--scenario", ".hidden"),
    _case(2, "unknown joint 'hip/knee'",
          "execute", "--joint", "hip/knee", "--strides", "3", "--backend", "grid"),
    # configs: malformed, oversized, duplicate keys, deep, unknown keys, out of range
    *[_case(2, message, "learn", *HIP, "--config", name)
      for name, message in CONFIG_ERRORS.items()],
    _case(2, "config file latin1.yaml is not valid YAML", "learn", *HIP, "--config", "latin1.yaml"),
    _case(2, "config file garbage.bin is not valid YAML",
          "learn", *HIP, "--config", "garbage.bin"),
    _case(2, "config file missing.yaml does not exist",
          "learn", *HIP, "--config", "missing.yaml"),
    _case(2, f"config file adir {NOT_FILE}", "learn", *HIP, "--config", "adir"),
    _case(2, f"config file zero {NOT_FILE}", "learn", *HIP, "--config", "zero"),
    _case(2, f"config file fifo {NOT_FILE}", "learn", *HIP, "--config", "fifo"),
    _case(2, CONFIG_ERRORS["not_yaml.yaml"], "config", "--config", "not_yaml.yaml"),
    _case(2, CONFIG_ERRORS["deep.yaml"], "config", "--config", "deep.yaml"),
    _case(2, CONFIG_ERRORS["unknown_key.yaml"], "config", "--config", "unknown_key.yaml"),
    _case(2, f"config file zero {NOT_FILE}", "config", "--config", "zero"),
    _case(2, CONFIG_ERRORS["duplicate_key.yaml"], "report", "--config", "duplicate_key.yaml"),
    _case(2, CONFIG_ERRORS["huge.yaml"], "reproduce", "--config", "huge.yaml", "--backend", "grid"),
    _case(2, CONFIG_ERRORS["nan.yaml"], "walk", "--robot", "thesis10",
          "--config", "nan.yaml", *BALL),
    _case(2, CONFIG_ERRORS["unknown_section.yaml"], "detect", "--config", "unknown_section.yaml"),
    _case(2, CONFIG_ERRORS["list.yaml"], "execute", *HIP, "--config", "list.yaml"),
    # lookup stores: missing table, corrupt, foreign, not a file
    _case(3, "no stored hip table for scenario 'default' and this configuration in "
          "results/lookup.sqlite; run `biped learn --joint hip --strides 3 --backend grid "
          "--results results` first", "execute", *HIP),
    _case(3, f"corrupt.sqlite {NOT_STORE}", "execute", *HIP, "--store", "corrupt.sqlite"),
    _case(3, "foreign.sqlite is an SQLite database but not a biped lookup store",
          "execute", *HIP, "--store", "foreign.sqlite"),
    _case(3, f"corrupt.sqlite {NOT_STORE}", "learn", *HIP, "--store", "corrupt.sqlite"),
    _case(3, "foreign.sqlite is an SQLite database but not a biped lookup store",
          "learn", *HIP, "--store", "foreign.sqlite"),
    _case(3, f"garbage.bin {NOT_STORE}", "learn", *HIP, "--store", "garbage.bin"),
    _case(3, f"lookup store adir {NOT_FILE}", "learn", *HIP, "--store", "adir"),
    _case(3, f"lookup store zero {NOT_FILE}", "learn", *HIP, "--store", "zero"),
    _case(3, f"lookup store fifo {NOT_FILE}", "learn", *HIP, "--store", "fifo"),
    _case(4, "cannot write results directory dangling: File exists",
          "learn", *HIP, "--results", "dangling"),
    # refused before the sighting, so no detect-* folder is written either
    _case(3, f"corrupt.sqlite {NOT_STORE}", "walk", "--robot", "thesis10",
          "--store", "corrupt.sqlite", *BALL),
    # images for detect --scene / --reference
    *[_case(2, f"scene image {name} cannot be read as an image",
            "detect", "--scene", name, "--reference", "REF")
      for name in ("garbage.bin", "empty.png", "truncated.png")],
    *[_case(2, f"scene image {name} does not exist",
            "detect", "--scene", name, "--reference", "REF")
      for name in ("missing.png", "dangling")],
    *[_case(2, f"scene image {name} {NOT_FILE}", "detect", "--scene", name, "--reference", "REF")
      for name in ("adir", "zero", "fifo")],
    *[_case(2, f"reference image {name} cannot be read as an image",
            "detect", "--scene", "REF", "--reference", name)
      for name in ("garbage.bin", "empty.png", "truncated.png")],
    # results (and other outputs) that cannot be written
    _case(4, "cannot write results directory afile: File exists; pass --results DIR",
          "learn", *HIP, "--results", "afile"),
    _case(4, "cannot write results directory afile/below: Not a directory",
          "learn", *HIP, "--results", "afile/below"),
    # the missing table is found first: execute reads the store before it writes
    _case(3, "no stored hip table", "execute", *HIP, "--results", "afile"),
    _case(4, "cannot write into afile/detect-ball-x1.50-y0.00-r0-orb-",
          "detect", "--results", "afile"),
    _case(4, "cannot write results directory afile/seed-00: Not a directory",
          "reproduce", "--backend", "grid", "--results", "afile"),
    _case(2, "results folder afile is a file, not a folder", "report", "--results", "afile"),
    _case(2, "results folder missing-folder does not exist; run `biped reproduce --results "
          "missing-folder` first", "report", "--results", "missing-folder"),
    _case(2, "no complete runs of this configuration (backend pybullet) under adir",
          "report", "--results", "adir"),
    _case(4, "cannot write results directory afile: File exists",
          "walk", "--robot", "thesis10", "--results", "afile", *BALL),
    _case(4, "cannot write results directory afile: File exists; pass another --out FILE",
          "gait", "--out", "afile/gait.png"),
    _case(4, "cannot write gait plot to adir: Is a directory", "gait", "--out", "adir"),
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
    commands = {args[0] for args, _, _ in CASES}
    assert commands == {"learn", "execute", "detect", "gait", "config", "reproduce", "report",
                        "walk"}
    assert len(CASES) >= 60
    assert set(CONFIG_ERRORS) == set(CONFIGS)


@pytest.mark.parametrize(("args", "expected_code", "message"), CASES,
                         ids=[" ".join(args)[:60] for args, _, _ in CASES])
def test_bad_input_is_one_line_and_touches_nothing(args, expected_code, message, tmp_path,
                                                   monkeypatch, capfd):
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
    assert code == expected_code, (out, err)
    assert "Traceback" not in err and "Traceback" not in out, err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("biped: error: ") and message in err, err
    after = _snapshot(ws)
    outside = {k for k in set(before) | set(after)
               if before.get(k) != after.get(k) and not k.startswith("results")}
    assert not outside, outside
    results = ws / "results"
    if results.is_dir() and code in (2, 3):  # refused before any work: nothing written
        assert not list(results.iterdir()), sorted(p.name for p in results.iterdir())
    if results.is_dir():
        assert not [p for p in results.rglob(".*")], "hidden temporaries left behind"
        for folder in (p for p in results.rglob("*") if p.is_dir()):
            assert (folder / "run.json").is_file() or any(folder.glob("*/run.json")), folder
