"""Where physics does decide: with the ZMP compensator off, the hip sweep falls.

configs/ablation_no_zmp.yaml switches off the support ankle's ZMP compensator. The run must
still finish (every fall recovered), every fall must be a row with Stable = False in the
Intermediate workbook, and the iterations must differ from the grid replica's.
"""

from pathlib import Path

import numpy as np
from openpyxl import load_workbook

from biped_cli.config import resolve
from biped_cli.experiments.single import simulate
from biped_cli.outputs.workbooks import INTERMEDIATE_HEADERS, PHYSICS_HEADERS, write_intermediate

ABLATION = Path(__file__).resolve().parents[1] / "configs" / "ablation_no_zmp.yaml"


def test_without_the_zmp_compensator_falls_are_recovered_and_in_the_workbook(tmp_path):
    cfg = resolve(ABLATION, {"run": {"backend": "pybullet", "seed": 0}})
    rec, _, _ = simulate(cfg, "hip", "learning", 2)
    steps = rec.steps
    falls = steps[~steps["stable"].astype(bool)]
    assert len(falls) > 0
    assert falls["counted"].all()  # a fall is an iteration, never hidden
    assert (falls["next_state"] == falls["state"]).all()  # the agent stays where it stood
    assert (falls["measured_deg"] < cfg.joints["hip"].goal_deg).all()

    grid = resolve(None, {"run": {"backend": "grid", "seed": 0}})
    rec_g, _, _ = simulate(grid, "hip", "learning", 2)
    assert rec.episodes["iterations"].iloc[0] > rec_g.episodes["iterations"].iloc[0]

    path = tmp_path / "Intermediate.xlsx"
    write_intermediate(rec, path)
    wb = load_workbook(path, read_only=True)
    col = (INTERMEDIATE_HEADERS + tuple(PHYSICS_HEADERS.values())).index("Stable")
    rows_per_sheet, falls_per_sheet = [], []
    for sheet in wb.worksheets:
        rows = list(sheet.iter_rows(min_row=2, values_only=True))
        rows_per_sheet.append(len(rows))
        falls_per_sheet.append(sum(1 for r in rows if not r[col]))
    np.testing.assert_array_equal(rows_per_sheet, rec.episodes["iterations"])
    np.testing.assert_array_equal(
        falls_per_sheet, [int((falls["episode"] == ep).sum()) for ep in rec.episodes["episode"]]
    )
