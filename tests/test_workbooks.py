"""Workbook round trip: sheet count, thesis headers and layout, values equal to the records."""

import numpy as np
import pytest
from openpyxl import load_workbook

from biped_cli.envs import make_env
from biped_cli.learning.runner import Rngs, learn
from biped_cli.outputs import sheets
from biped_cli.outputs.workbooks import (
    GRAPH_HEADERS,
    INTERMEDIATE_HEADERS,
    TIME_UNIT,
    UNIT_NOTES,
    final_headers,
    sheet_name,
    write_all,
)

N = 12


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    from biped_cli.config import resolve

    cfg = resolve(None, {"run": {"backend": "grid"}})
    rec = learn(make_env(cfg, "hip"), cfg, N, Rngs.from_seed(3, "hip")).records
    folder = tmp_path_factory.mktemp("wb")
    paths = write_all(rec, folder, "hip", "learning", N, cfg.task.actions)
    return rec, paths


def test_file_names(written):
    _, paths = written
    assert {p.name for p in paths.values()} == {
        "Intermediate_HIP_learning_12.xlsx",
        "Final_HIP_learning_12.xlsx",
        "Graph_HIP_learning_12.xlsx",
    }


def test_intermediate_round_trip(written):
    rec, paths = written
    wb = load_workbook(paths["Intermediate"], read_only=True)
    assert len(wb.sheetnames) == N
    for ep in (1, N):
        rows = list(wb[sheet_name(ep)].iter_rows(values_only=True))
        assert rows[0] == INTERMEDIATE_HEADERS
        steps = rec.steps[(rec.steps["episode"] == ep) & rec.steps["counted"]]
        assert len(rows) - 1 == len(steps)
        got = np.array(rows[1:], dtype=float)
        want = steps[
            [
                "random",
                "action",
                "state_deg",
                "next_state_deg",
                "reward",
                "epsilon",
                "time_s",
                "distance",
            ]
        ].to_numpy(dtype=float)
        np.testing.assert_allclose(got, want, rtol=1e-12)
        assert got[0, 2] == -45.0  # states as angles in degrees


def test_final_layout_round_trip(written):
    rec, paths = written
    wb = load_workbook(paths["Final"], read_only=True)
    assert len(wb.sheetnames) == N
    ws = wb[sheet_name(N)]
    rows = list(ws.iter_rows(values_only=True))
    assert list(rows[0][:28]) == final_headers(21, 2)
    assert rows[0][:7] == (
        "Iterations",
        "Mean Random",
        "Total Reward",
        "Total Time",
        "Q(:,1)",
        "Q(:,2)",
        "C",
    )
    assert rows[0][27] == "Action 21"
    ep = rec.episodes.iloc[-1]
    assert rows[1][0] == ep["iterations"]
    assert rows[1][1] == pytest.approx(ep["mean_random"])
    assert rows[1][2] == pytest.approx(ep["total_reward"])
    q = np.array([r[4:6] for r in rows[1:22]], dtype=float)
    np.testing.assert_allclose(q, rec.q[-1])
    np.testing.assert_allclose([r[6] for r in rows[1:22]], rec.q[-1].max(axis=1))
    assert list(rows[1][7:28]) == np.argmax(rec.q[-1], axis=1).tolist()
    # labels at A24, A27, A30 with their sequences in the row below (1-based rows)
    assert (rows[23][0], rows[26][0], rows[29][0]) == (
        "Start State :",
        "Action Taken :",
        "Next State :",
    )
    # every move, the uncounted goal move last: three sequences of one length, Iterations + 1
    steps = rec.steps[rec.steps["episode"] == N]
    starts, taken, nexts = ([v for v in rows[r] if v is not None] for r in (24, 27, 30))
    assert starts == steps["state_deg"].tolist()
    assert taken == steps["action"].tolist()
    assert nexts == steps["next_state_deg"].tolist()
    assert len(starts) == len(taken) == len(nexts) == ep["iterations"] + 1
    assert starts[1:] == nexts[:-1]  # lined up: each move starts where the last one ended


def test_graph_round_trip(written):
    rec, paths = written
    wb = load_workbook(paths["Graph"], read_only=True)
    assert len(wb.sheetnames) == 1
    rows = list(wb.worksheets[0].iter_rows(values_only=True))
    assert rows[0] == GRAPH_HEADERS
    got = np.array(rows[1:], dtype=float)
    want = rec.episodes[
        ["episode", "iterations", "mean_random", "total_reward", "total_time_s"]
    ].to_numpy(dtype=float)
    np.testing.assert_allclose(got, want)


def _shown(v) -> str:
    return f"{v:.10g}" if isinstance(v, float) else str(v)


def _width(ws, column: int) -> float | None:
    """The width of 1-based ``column``: a <col> element may span several equal columns."""
    for dim in ws.column_dimensions.values():
        if dim.min is not None and dim.min <= column <= dim.max:
            return dim.width
    return None


@pytest.mark.parametrize("kind", ["Intermediate", "Final", "Graph"])
def test_sheets_print_readably(written, kind):
    """Header row frozen; every used column at least as wide as its header and its values."""
    _, paths = written
    wb = load_workbook(paths[kind])
    for ws in (wb.worksheets[0], wb.worksheets[-1]):
        assert ws.freeze_panes == "A2"
        for col in ws.iter_cols(min_row=1, max_row=min(ws.max_row, 23)):
            letter = col[0].column_letter
            shown = [_shown(c.value) for c in col if c.value is not None]
            if shown:
                longest = max(len(t) for t in shown)
                width = _width(ws, col[0].column)
                assert width is not None and width >= min(longest, 38), (kind, letter, width)


@pytest.mark.parametrize(
    ("kind", "header"), [("Intermediate", "Time"), ("Final", "Total Time"), ("Graph", "Total Time")]
)
def test_time_headers_state_their_unit(written, kind, header):
    """The thesis's header text unchanged; its unit in the header cell's comment."""
    _, paths = written
    ws = load_workbook(paths[kind]).worksheets[0]
    cell = next(c for c in ws[1] if c.value == header)
    assert cell.comment is not None and cell.comment.text == UNIT_NOTES[header]
    assert cell.comment.text.startswith(f"Unit: {TIME_UNIT}.")


def test_final_sheets_print_landscape_one_page_wide(written):
    """A Final sheet is too wide for portrait: landscape, fitted to width, header repeated."""
    _, paths = written
    wb = load_workbook(paths["Final"])
    for ws in (wb.worksheets[0], wb.worksheets[-1]):
        setup = ws.page_setup
        assert setup.orientation == "landscape"
        assert ws.sheet_properties.pageSetUpPr.fitToPage
        assert setup.fitToWidth in (None, 1) and setup.fitToHeight == 0  # None: 1, the default
        assert ws.print_title_rows == "$1:$1"
    graph = load_workbook(paths["Graph"]).worksheets[0]
    assert graph.page_setup.orientation is None  # five columns print portrait


def _contents(path):
    def cells(ws):
        return [[(c.value, c.comment and c.comment.text) for c in row] for row in ws.iter_rows()]

    wb = load_workbook(path)
    return [
        (ws.title, ws.freeze_panes, [_width(ws, c) for c in range(1, ws.max_column + 1)], cells(ws))
        for ws in wb.worksheets
    ]


def test_big_workbooks_stream_rows_and_read_the_same(written, tmp_path, monkeypatch):
    """Past IN_MEMORY_CELLS a workbook is streamed row by row; its contents do not change."""
    rec, paths = written
    monkeypatch.setattr(sheets, "IN_MEMORY_CELLS", -1)
    streamed = write_all(rec, tmp_path, "hip", "learning", N, (0, 1))
    for kind, path in paths.items():
        assert _contents(streamed[kind]) == _contents(path), kind
