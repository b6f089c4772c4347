"""The chapter-8 section says what its verdicts stand on (issue 20 items 1 and 11): every verdict
cell carries its qualification, unguided walks are reported rather than dropped, the gap
figures are of the clean stops only, and every walk folder and film is linked."""

from __future__ import annotations

import json
from pathlib import Path

from biped_cli.report.doc import Table, to_html, to_markdown
from biped_cli.report.walk import walk_blocks

#: a guided tables walk's run.json (the keys the report reads)
WALK = {
    "seed": 0, "outcome": "reached", "trajectory": "tables", "guide": "sagittal",
    "robot": "thesis10", "ball_xy_m": [1.5, 0.0], "phase": "execution",
    "stop_band_m": [0.05, 0.3], "stop_gap_m": 0.17, "falls": 0, "steps": 6,
    "fall_reason": None, "distance_walked_m": 0.9, "ball_moved_m": 0.0, "ball_touched": False,
    "end_speed_mps": 0.0, "relocalized": 2,
    "looks": [{"t_s": 1.0, "expected_in_view": True, "found": True, "ball_x_est_m": 1.5}] * 2,
    "speed_mps": 0.2, "tracking_rms_deg": 2.0, "reference_jerk_deg_s3": 400.0,
    "tables": {"phase": "execution", "count": 28, "hand_quantised": 28}, "ranging": "camera",
}


def _write(results: Path, name: str, film: bool = True, **change) -> Path:
    folder = results / f"walk-{name}"
    folder.mkdir(parents=True)
    (folder / "run.json").write_text(json.dumps({**WALK, **change}))
    if film:
        (folder / "walk.gif").write_bytes(b"GIF89a")
    return folder


def _section(tmp_path, hand_quantised: int = 28):
    res = tmp_path / "results"
    for k, x in enumerate((1.2, 1.5, 2.0)):
        tables = {**WALK["tables"], "hand_quantised": hand_quantised if k == 0 else 28}
        _write(res, f"tables-sagittal-x{x}", ball_xy_m=[x, 0.0], tables=tables)
        _write(res, f"gait-sagittal-x{x}", trajectory="gait", ball_xy_m=[x, 0.0],
               stop_gap_m=0.1 + 0.05 * k, tables={"phase": "none"})
    # the gait's swing pushed this ball: missed; its gap is no stop's gap
    _write(res, "gait-sagittal-x2.5", trajectory="gait", ball_xy_m=[2.5, 0.0],
           outcome="missed", stop_gap_m=1.6, ball_moved_m=1.4, ball_touched=True)
    _write(res, "tables-none-x1.5", film=False, guide="none", outcome="fell", steps=6,
           falls=1, fall_reason="torso origin at 0.60 m, torso rolled 58 deg sideways")
    out = tmp_path / "rep"
    out.mkdir()
    return walk_blocks(res, out), out


def test_every_verdict_says_what_it_holds_on(tmp_path):
    blocks, _ = _section(tmp_path)
    verdicts = next(b for b in blocks if isinstance(b, Table) and b.header[0] == "thesis claim")
    cells = [row[2] for row in verdicts.rows]
    assert all(c.startswith("holds; ") for c in cells), cells
    assert "quantised gait: in 3 of 3 walks (seed 0)" in cells[0]
    assert "same as quantising the gait by hand" in cells[0]
    assert all("sagittal guide does all lateral balancing" in c for c in cells[:2])
    assert "ranged by the camera model" in cells[2]


def test_a_walk_whose_chains_are_not_a_hand_quantisation_is_counted(tmp_path):
    blocks, _ = _section(tmp_path, hand_quantised=27)
    verdicts = next(b for b in blocks if isinstance(b, Table) and b.header[0] == "thesis claim")
    assert "in 2 of 3 walks" in verdicts.rows[0][2]


def test_unguided_walks_are_reported_not_dropped(tmp_path):
    blocks, _ = _section(tmp_path)
    (unguided,) = [b for b in blocks if isinstance(b, Table) and "without the guide" in b.caption]
    assert unguided.rows == (("1.50, +0.00", "tables", "0", "fell", "6",
                              "torso origin at 0.60 m, torso rolled 58 deg sideways"),)
    assert "1 walks, 1 fell" in unguided.caption


def test_the_gap_figures_are_of_the_clean_stops_only(tmp_path):
    blocks, _ = _section(tmp_path)
    ablation = next(b for b in blocks if isinstance(b, Table) and b.header[0] == "trajectory")
    gait = next(r for r in ablation.rows if r[0] == "gait")
    # 4 walks, 3 reached in the band; the pushed ball's 1.6 m is not in the mean
    assert gait[1:5] == ("4", "3", "0", "3/4")
    assert gait[5] == "0.150 ± 0.041 (0.100–0.200)"


def test_every_walk_folder_and_film_is_linked(tmp_path):
    blocks, out = _section(tmp_path)
    links = blocks[-1]
    assert links.header == ("walk folder", "outcome", "film") and len(links.rows) == 8
    row = next(r for r in links.rows if "tables-sagittal-x1.5" in r[0])
    assert row[0] == "[walk-tables-sagittal-x1.5](../results/walk-tables-sagittal-x1.5/)"
    assert row[2] == "[walk.gif](../results/walk-tables-sagittal-x1.5/walk.gif)"
    unfilmed = next(r for r in links.rows if "tables-none" in r[0])
    assert unfilmed[2] == "–"
    page = to_html([links], "t", out)
    assert '<a href="../results/walk-tables-sagittal-x1.5/walk.gif">walk.gif</a>' in page
    assert "(../results/walk-tables-sagittal-x1.5/walk.gif)" in to_markdown([links])
