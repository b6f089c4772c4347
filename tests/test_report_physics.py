"""The report's physics section, from run folders written by the real CLI."""

import pandas as pd

from biped_cli.config import resolve
from biped_cli.report.data import load
from biped_cli.report.physics import HEADER, physics_rows


def test_physics_runs_get_a_row_per_joint_and_phase_with_every_fall(cli, tmp_path):
    results = tmp_path / "results"
    for phase in ("learn", "execute"):
        code, _, err = cli(phase, "--joint", "knee", "--strides", "3", "--results", results, "-q")
        assert code == 0, err
    rows = physics_rows(load(results, resolve(None)))
    assert [r[:3] for r in rows] == [("knee", "learning", "1"), ("knee", "execution", "1")]
    learning = pd.read_csv(next(results.glob("knee-learning-*/steps.csv")))
    for png in results.glob("knee-*/physics.png"):  # the physics plot of each pybullet run
        assert png.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert len(list(results.glob("knee-*/physics.png"))) == 2
    row = dict(zip(HEADER, rows[0]))
    assert int(row["Moves"]) == int(learning["counted"].sum())
    assert int(row["Falls"]) == int((~learning["stable"].astype(bool)).sum()) == 0
    assert 0 <= float(row["Max |measured - commanded| (deg)"]) < 0.5
    assert float(row["Smallest support margin (m)"]) > 0
    code, _, err = cli("report", "--results", results)
    assert code == 0, err
    md = (results / "report" / "report.md").read_text()
    assert "## Physics: falls and joint tracking" in md and "| knee | execution | 1 |" in md


def test_grid_runs_have_no_physics_section(cli, tmp_path):
    results = tmp_path / "results"
    code, _, err = cli("learn", "--joint", "hip", "--strides", "3", "--backend", "grid",
                       "--results", results, "-q")  # fmt: skip
    assert code == 0, err
    assert physics_rows(load(results, resolve(None, {"run": {"backend": "grid"}}))) == []
    assert not list(results.glob("*/physics.png"))
