"""Every walk setting has a range in its field metadata, checked by one validator; every number
that scales a walk's work or memory is bounded (config/limits.py), before any work starts.

- The metadata covers every walk field, and the validator refuses a value just outside each
  range and accepts one just inside (a property over the metadata, not a list of examples).
- `biped walk` with a bad setting exits 2 with one line naming the setting, and writes nothing.
- A ball farther than any walk is unreachable (22) before anything is written; a ball level
  with the robot is "beside" it, not "behind".
- A sweep planning more tasks than the limit is refused before it plans.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from biped_cli.config import limits
from biped_cli.config.ranges import Range, check_ranges, unranged
from biped_cli.config.vision import VisionConfig
from biped_cli.config.walk import WalkConfig
from biped_cli.experiments import sweep, walkstudy


def test_every_walk_field_has_a_range_or_choices():
    assert unranged(WalkConfig) == []
    assert WalkConfig().validate() == []


def _just(rng: Range, outside: bool, whole: bool) -> list[float]:
    """Values just outside (or just inside) each finite end of ``rng``."""
    eps = 1 if whole else 1e-9
    out = []
    if rng.lo is not None:
        edge = rng.lo + (eps if rng.lo_open else 0)
        out.append(edge - eps if outside else edge)
    if rng.hi is not None:
        edge = rng.hi - (eps if rng.hi_open else 0)
        out.append(edge + eps if outside else edge)
    return out


@pytest.mark.parametrize("settings", [WalkConfig(), VisionConfig()], ids=["walk", "vision"])
def test_the_one_validator_holds_every_field_to_its_metadata(settings):
    section = "walk" if isinstance(settings, WalkConfig) else "vision"
    checked = 0
    for f in dataclasses.fields(settings):
        default = getattr(settings, f.name)
        if "choices" in f.metadata:
            bad = dataclasses.replace(settings, **{f.name: "no-such-choice"})
            assert any(p.startswith(f"{section}.{f.name} must be ")
                       for p in check_ranges(section, bad))
        rng = f.metadata.get("range")
        if rng is None:
            continue
        whole = isinstance(default if not isinstance(default, tuple) else default[0], int)
        for outside in (True, False):
            for v in _just(rng, outside, whole):
                v = int(v) if whole else float(v)
                value = tuple(v for _ in default) if isinstance(default, tuple) else v
                problems = check_ranges(section, dataclasses.replace(settings, **{f.name: value}))
                named = [p for p in problems if p.startswith(f"{section}.{f.name} must be ")]
                assert bool(named) == outside, (f.name, value, problems)
                checked += 1
    assert checked >= (40 if section == "walk" else 2)


def test_range_texts_keep_the_configs_style():
    assert Range(0, None, lo_open=True).text(False) == "> 0"
    assert Range(1, None).text(True) == ">= 1"
    assert Range(1, 50).text(True) == "in 1..50"
    assert Range(0, 1, True, True).text(False) == "in (0, 1)"
    assert Range(0, 10, lo_open=True).text(False) == "in (0, 10]"


WALK = ("walk", "--robot", "thesis10", "--ball", "1.5", "0", "-q")

#: YAML -> what the one-line message must say; each is refused before anything is written
BAD = {
    "walk:\n  blend_cycles: 0\n": "walk.blend_cycles must be in (0, 20], got 0.0",
    "walk:\n  period_s: 100000\n": "walk.period_s must be in (0, 10], got 100000.0",
    "walk:\n  max_walk_s: 1000000000\n": "walk.max_walk_s must be in (0, 300], got 1000000000.0",
    "walk:\n  stand_s: 1000000000\n": "walk.stand_s must be in [0, 30], got 1000000000.0",
    "walk:\n  stand_s: -1\n": "walk.stand_s must be in [0, 30], got -1.0",
    "walk:\n  velocity_gain: -1\n": "walk.velocity_gain must be in [0, 10], got -1.0",
    "walk:\n  zmp_clip_deg: -5\n": "walk.zmp_clip_deg must be in [0, 45], got -5.0",
    "walk:\n  max_pause_s: -0.3\n": "walk.max_pause_s must be in [0, 30], got -0.3",
    "walk:\n  landing_gate: -0.04\n": "walk.landing_gate must be in [0, 1), got -0.04",
    "walk:\n  stop_aim_m: {tables: -0.2}\n": "walk.stop_aim_m.tables must be in [0, 2], got -0.2",
    "walk:\n  odo_slip_m: {gait: 0.5}\n": "walk.odo_slip_m.gait must be in [-0.1, 0.1], got 0.5",
    "walk:\n  odo_slip_capped_m: 0.02\n": "walk.odo_slip_capped_m must be a mapping of keys",
    "walk:\n  stop_aim_m: {sideways: 0.1}\n": "unknown key walk.stop_aim_m.sideways (known: gait",
    "walk:\n  stop_aim_m: {gait: fast}\n": "walk.stop_aim_m.gait must be a number, got 'fast'",
    "walk:\n  max_lateral_m: -0.15\n": "walk.max_lateral_m must be in [0, 5], got -0.15",
    "walk:\n  stop_band_m: [-100, 100]\n": "walk.stop_band_m must be in [0, 5] each",
    "walk:\n  look_size_px: [100000, 100000]\n": "walk.look_size_px must be in 16..4096 each",
    "vision:\n  image_width: 100000\n": "vision.image_width must be in 16..4096, got 100000",
    "walk:\n  table_strides: 2000000\n": "walk.table_strides must be in 1..1000000",
    "walk:\n  gif_fps: 30\n  gif_size_px: [1280, 1280]\n": "over the limit of 500 MB",
    "walk:\n  gif_fps: 3\n  gif_size_px: [1280, 1280]\n": "MB of GIF frames",
    "walk:\n  table_strides: 100000\n": "could record",
}


@pytest.mark.parametrize("yaml_text", list(BAD), ids=[t.split("\n")[1].strip() for t in BAD])
def test_a_bad_walk_setting_is_refused_before_any_work(tmp_path, cli, yaml_text):
    (tmp_path / "c.yaml").write_text(yaml_text)
    results = tmp_path / "results"
    code, _, err = cli(*WALK, "--config", tmp_path / "c.yaml", "--results", results)
    assert code == 2, err
    assert BAD[yaml_text] in err and len(err.splitlines()) == 1, err
    assert not results.exists()


def test_a_ball_beyond_any_walk_is_unreachable_and_writes_nothing(tmp_path, cli):
    results = tmp_path / "results"
    for ball in (("1e250", "0"), ("0", "-1e250"), ("101", "0")):
        code, _, err = cli("walk", "--robot", "thesis10",
                           "--ball", *ball, "-q", "--results", results)
        assert code == 22, err
        assert "beyond any walk (at most 100 m" in err and len(err.splitlines()) == 1, err
        assert not results.exists()


def test_a_ball_level_with_the_robot_is_beside_it(tmp_path, cli):
    code, _, err = cli("walk", "--robot", "thesis10",
                       "--ball", "0", "1.0", "-q", "--results", tmp_path / "r")
    assert code == 22, err
    assert "the ball is beside the robot" in err and "behind" not in err


@pytest.mark.parametrize("study", ["walk", "thesis", "all"])
def test_a_sweep_over_the_task_limit_is_refused_before_planning(tmp_path, cli, study):
    code, _, err = cli("reproduce", "--study", study, "--seeds", "1000000000", "--backend",
                       "grid", "--results", tmp_path / "r", "-q")
    assert code == 2, err
    assert f"over the limit of {limits.MAX_SWEEP_TASKS:,}" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_the_sweeps_walk_positions_are_the_studys():
    assert sweep.WALK_POSITIONS == len(walkstudy.GAPS_M)


def test_film_bytes_grow_with_size_rate_and_length():
    w = WalkConfig()
    base = limits.film_bytes(w)
    assert base == (math.ceil(w.gif_fps * limits.walk_seconds(w)) + 1) * 320 * 240 * 8
    assert limits.film_bytes(dataclasses.replace(w, gif_fps=0.0)) == 0
    assert limits.film_bytes(dataclasses.replace(w, gif_size_px=(640, 480))) == 4 * base
