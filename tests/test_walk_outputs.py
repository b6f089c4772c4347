"""Walk.xlsx from a walk's records (no physics): both sheets frozen and sized, the Run sheet
names the ball's position and the stop band."""

import math

import numpy as np
from openpyxl import load_workbook

from biped_cli.locomotion.protocol import Outcome
from biped_cli.locomotion.records import StrideRecord, WalkResult
from biped_cli.outputs.walk import RUN_HEADERS, STRIDE_HEADERS, write_workbook


def _result() -> WalkResult:
    strides = [
        StrideRecord(1, "left", 0.0, 0.6, 0.05, 0.1, 0.1, 1.02, 1.01, True, 0.012, 3.5),
        StrideRecord(2, "right", 0.6, 1.2, 0.15, 0.1, 0.1, 0.91, 0.9, np.bool_(False), math.inf,
                     4.25, fell=True),
    ]
    return WalkResult(Outcome.FELL, "torso pitch", strides, {}, float("nan"), 0.2, 0.0, False, 0.0,
                      1.2, 3.0)


def _width(ws, column: int) -> float | None:
    for dim in ws.column_dimensions.values():
        if dim.min is not None and dim.min <= column <= dim.max:
            return dim.width
    return None


def test_walk_workbook_sheets_and_run_facts(tmp_path):
    path = tmp_path / "Walk.xlsx"
    write_workbook(path, _result(), {"guide": "sagittal", "trajectory": "tables"}, (1.1, -0.05),
                   (0.05, 0.30))
    wb = load_workbook(path)
    strides, run = wb["Strides"], wb["Run"]
    rows = list(strides.values)
    assert rows[0] == STRIDE_HEADERS
    assert rows[2][:2] == (2, "right") and rows[2][8] is False and rows[2][11] is True
    assert rows[2][9] is None  # an infinite margin (no support) is an empty cell
    facts = dict(list(run.values)[1:])
    assert list(run.values)[0] == RUN_HEADERS
    assert facts["ball_x_m"] == 1.1 and facts["ball_y_m"] == -0.05
    assert (facts["stop_band_low_m"], facts["stop_band_high_m"]) == (0.05, 0.30)
    assert facts["outcome"] == "fell" and facts["stop_gap_m"] is None and facts["strides"] == 1
    for ws in (strides, run):
        assert ws.freeze_panes == "A2"
        for col in ws.iter_cols():
            longest = max(len(str(c.value)) for c in col if c.value is not None)
            assert _width(ws, col[0].column) >= min(longest, 38), (ws.title, col[0].column)
