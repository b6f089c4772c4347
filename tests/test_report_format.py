"""The report's numbers: one precision per column, and `biped report` says where it wrote."""

from __future__ import annotations

import re

from biped_cli.report import build
from biped_cli.report.fmt import fixed, sci
from biped_cli.report.walk import _row


def test_fixed_and_scientific_formats():
    assert fixed(0.16293, 3) == "0.163" and fixed(0.0004956, 3) == "0.000"
    assert fixed(None, 2) == "–" and fixed(float("nan"), 2) == "–"
    assert sci(191_400.0) == "1.91 × 10⁵" and sci(47_400.0) == "4.74 × 10⁴"
    assert sci(-0.00123) == "-1.23 × 10⁻³" and sci(0.0) == "0" and sci(None) == "–"


def _walk(gap: float, jerk: float, **extra) -> dict:
    return {"steps": 10, "outcome": "reached", "stop_gap_m": gap, "falls": 0,
            "distance_walked_m": 1.23456, "speed_mps": 0.1687, "tracking_rms_deg": 0.9312,
            "reference_jerk_deg_s3": jerk, **extra}


def test_the_walk_table_reads_at_one_precision_per_column():
    rows = [_row("tables", [_walk(0.1629, 191_400.0), _walk(0.1631, 190_000.0)], (0.05, 0.3)),
            _row("gait", [_walk(0.15, 47_400.0), _walk(0.1, 47_000.0)], (0.05, 0.3))]
    for row in rows:
        mean, sd = row[5].split(" (")[0].split(" ± ")
        assert re.fullmatch(r"\d\.\d{3}", mean) and re.fullmatch(r"\d\.\d{3}", sd), row[5]
        assert re.fullmatch(r"\d\.\d{3}", row[6]) and re.fullmatch(r"\d\.\d{3}", row[7])
        assert re.fullmatch(r"\d\.\d{2}", row[8])
        assert re.fullmatch(r"\d\.\d{2} × 10[⁰¹²³⁴⁵⁶⁷⁸⁹]+", row[9]), row[9]
    assert rows[0][5] == "0.163 ± 0.000 (0.163–0.163)" and rows[0][9] == "1.91 × 10⁵"


def test_a_walks_only_report_says_where_it_wrote(cli, tmp_path, monkeypatch):
    where = tmp_path / "rep"
    monkeypatch.setattr(build, "build_report", lambda *a, **k: build.ReportOutcome(
        where, 0, 0, 0, 0, 1, walks=3))
    code, out, err = cli("report", "--results", str(tmp_path), "--backend", "grid")
    assert code == 0, err
    assert out.splitlines() == ["3 walks, no chapter-9 runs: the walk section only",
                                f"wrote {where}"]
