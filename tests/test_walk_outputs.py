"""Walk.xlsx from a walk's records (no physics): both sheets frozen and sized, the Run sheet
names the ball's position and the stop band."""

import math

import numpy as np
from openpyxl import load_workbook

from biped_cli.locomotion.protocol import Outcome
from biped_cli.locomotion.records import StrideRecord, WalkResult
from biped_cli.outputs.walk import RUN_HEADERS, STEP_HEADERS, write_workbook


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
    strides, run = wb["Steps"], wb["Run"]
    rows = list(strides.values)
    assert rows[0] == STEP_HEADERS
    assert rows[2][:2] == (2, "right") and rows[2][8] is False and rows[2][12] is True
    assert rows[2][9] is None  # an infinite margin (no support) is an empty cell
    assert rows[2][10] is None  # no ticks: no median margin
    facts = dict(list(run.values)[1:])
    assert list(run.values)[0] == RUN_HEADERS
    assert facts["ball_x_m"] == 1.1 and facts["ball_y_m"] == -0.05
    assert (facts["stop_band_low_m"], facts["stop_band_high_m"]) == (0.05, 0.30)
    assert facts["outcome"] == "fell" and facts["stop_gap_m"] is None and facts["steps"] == 1
    for ws in (strides, run):
        assert ws.freeze_panes == "A2"
        for col in ws.iter_cols():
            longest = max(len(str(c.value)) for c in col if c.value is not None)
            assert _width(ws, col[0].column) >= min(longest, 38), (ws.title, col[0].column)


def _walked(n: int = 400) -> WalkResult:
    """A walk's records with ticks (no physics): two steps, a ball 1.5 m ahead, a film."""
    from biped_cli.locomotion.records import STAGES, TICK_FIELDS

    t = np.arange(n) * 0.02
    ticks = {name: np.zeros(n) for name in TICK_FIELDS}
    ticks.update(t_s=t, torso_x_m=0.1 * t, ball_x_m=np.full(n, 1.5), ball_y_m=np.zeros(n),
                 zmp_margin_m=np.where(t < 4.0, 0.05, 0.01),
                 stage=np.where(t < 6.0, STAGES["walk"], STAGES["still"]).astype(float))
    strides = [StrideRecord(0, "left", 0.0, 4.0, 0.2, 0.15, 1.0, 1.0, True, 0.0, 3.0,
                            foot_xy_m=(0.15, 0.09)),
               StrideRecord(1, "right", 4.0, 6.0, 0.4, 0.15, 0.2, 0.163, True, 0.0, 3.0,
                            foot_xy_m=(0.3, -0.09))]
    frame = np.full((60, 80, 3), 90, np.uint8)
    film = [(0.5 * k, frame, frame) for k in range(4)]
    return WalkResult("reached", None, strides, ticks, 0.163, 0.4, 0.0, False, 0.0, 8.0, 1.0,
                      film=film)


def test_the_median_margin_is_of_each_steps_walking_ticks(tmp_path):
    from biped_cli.outputs.walk import median_margin

    result = _walked()
    assert median_margin(result, result.strides[0]) == 0.05
    assert median_margin(result, result.strides[1]) == 0.01


def test_the_plots_say_what_they_show(tmp_path, monkeypatch):
    """walk_progress: two panels, positions and the gap with the band; walk_joints: titles
    clear of the axes above; walk_footprints: the gap marked (issue 20 item 9)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from biped_cli.outputs import plots, walk_plots

    figs = {}
    monkeypatch.setattr(plots, "save_figure", lambda fig, path, **k: figs.update({path.name: fig}))
    result, label = _walked(), {"guide": "sagittal", "trajectory": "tables"}
    walk_plots.plot_progress(tmp_path / "p.png", result, label, (0.05, 0.30))
    walk_plots.plot_joints(tmp_path / "j.png", result, label)
    walk_plots.plot_footprints(tmp_path / "f.png", result, label, (1.5, 0.0), 0.11, (0.15, 0.09))
    where, gap = figs["p.png"].axes
    assert "x (m)" in where.get_ylabel() and "ball surface (m)" in gap.get_ylabel()
    assert "ball centre x" in [ln.get_label() for ln in where.get_lines()]
    assert any("stop band 0.05-0.3 m" == p.get_label() for p in gap.patches)
    joints = figs["j.png"]
    FigureCanvasAgg(joints).draw()
    render = joints.canvas.get_renderer()
    top, bottom = joints.axes[:3], joints.axes[3:]
    for above, below in zip(top, bottom):
        assert not below.title.get_window_extent(render).overlaps(above.get_tightbbox(render))
    texts = [t.get_text() for t in figs["f.png"].axes[0].texts]
    assert "gap 0.163 m" in texts


def test_the_film_is_640_wide_and_ends_on_the_outcome(tmp_path):
    from PIL import Image

    from biped_cli.outputs.walk import ending
    from biped_cli.outputs.walk_film import HOLD_S, write_film

    result = _walked()
    text = ending(result, (0.05, 0.30))
    assert text == ("reached after 2 steps: stop gap 0.163 m (band 0.05-0.3 m), leading toe "
                    "to ball surface")
    write_film(tmp_path / "walk.gif", result.film, {"guide": "sagittal", "trajectory": "tables"},
               8.0, text)
    with Image.open(tmp_path / "walk.gif") as gif:
        assert gif.size == (160, 60 + 22) and gif.n_frames == len(result.film) + 1
        gif.seek(gif.n_frames - 1)
        assert gif.info["duration"] == int(1000 * HOLD_S)
