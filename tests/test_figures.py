"""Time figures: one slow episode must not hide the typical ones; units, names, resolution."""

import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from biped_cli.config import resolve
from biped_cli.envs import make_env
from biped_cli.learning.runner import Rngs, learn
from biped_cli.outputs import plots
from biped_cli.outputs.workbooks import TIME_UNIT
from biped_cli.report import figures
from biped_cli.report.figures import FigureWriter

README = Path(__file__).resolve().parents[1] / "README.md"


def spiky(n: int = 200, seed: int = 0) -> np.ndarray:
    """Episode times around 5 ms with 10 % noise, and one episode 40 times slower."""
    t = 5e-3 * (1 + 0.1 * np.random.default_rng(seed).standard_normal(n))
    t[n // 3] = 0.2
    return t


def axis_fraction(ax, y: np.ndarray) -> np.ndarray:
    """Where on the y axis (0 bottom, 1 top) the values sit, in the axis's own scale."""
    lo, hi = ax.get_ylim()
    f = ax.yaxis.get_transform().transform
    return (f(y) - f(lo)) / (f(hi) - f(lo))


def assert_typical_in_middle(ax, y: np.ndarray) -> None:
    typical = y[(y >= np.percentile(y, 10)) & (y <= np.percentile(y, 90))]
    frac = axis_fraction(ax, typical)
    assert frac.min() >= 0.1 and frac.max() <= 0.9, (frac.min(), frac.max())


def capture(monkeypatch, module) -> dict:
    """Replace ``module.save_figure`` so a test can inspect the figures instead of files."""
    saved = {}
    monkeypatch.setattr(module, "save_figure", lambda fig, path, **kw: saved.update({path: fig}))
    return saved


def test_run_plot_keeps_typical_episodes_visible(monkeypatch, tmp_path):
    cfg = resolve(None, {"run": {"backend": "grid"}})
    rec = learn(make_env(cfg, "hip"), cfg, 60, Rngs.from_seed(0, "hip")).records
    rec.episodes["total_time_s"] = spiky(60)
    saved = capture(monkeypatch, plots)
    plots.write_plots(rec, tmp_path, "HIP learning")
    (ax,) = saved[tmp_path / "total_time.png"].axes
    assert ax.get_yscale() == "log"
    assert_typical_in_middle(ax, rec.episodes["total_time_s"].to_numpy())
    assert f"({TIME_UNIT}" in ax.get_ylabel()
    assert any("1 beyond the axis" in t.get_text() for t in ax.get_legend().get_texts())


class OneSeed:
    """The little of a ResultSet the time figures read: one seed, 200 episodes, one spike."""

    def __init__(self) -> None:
        self.config = resolve(None, {"run": {"backend": "grid"}})

    def strides(self, joint, phase):
        return [200]

    def matrix(self, joint, phase, strides, column, *rest):
        return spiky(strides, seed=len(joint))[None, :]


@pytest.mark.parametrize("kind", ["total_time", "combined"])
def test_report_time_figures_keep_typical_episodes_visible(monkeypatch, tmp_path, kind):
    saved = capture(monkeypatch, figures)
    writer = FigureWriter(OneSeed(), tmp_path)
    if kind == "total_time":
        block = writer.total_time("hip", "learning")
        assert block.path == "figures/fig_9_16_hip_learning_time.png"
    else:
        block = writer.combined("total_time_s", "9.30", f"Total time ({TIME_UNIT})", time=True)
        assert block.path == "figures/fig_9_30_combined_total_time_s.png"  # named and plotted in s
    assert "log axis" in block.caption and f"time in {TIME_UNIT}" in block.caption
    (fig,) = saved.values()
    for ax in fig.axes:
        assert ax.get_yscale() == "log"
        assert ax.get_ylabel() == f"Total time ({TIME_UNIT})"
        assert_typical_in_middle(ax, spiky(200))


def test_time_limits_pad_a_constant_series():
    lo, hi = plots.time_limits(np.full(10, 0.01))
    assert lo < 0.01 < hi
    assert plots.time_limits(np.zeros(5)) is None  # nothing positive to put on a log axis


def test_readme_units_match_the_plots():
    """The README's units table gives every time column the unit the plots use."""
    rows = [
        line for line in README.read_text().splitlines() if re.match(r"\| \w+ \| `.*Time`", line)
    ]
    assert {r.split("|")[1].strip() for r in rows} == {"Intermediate", "Final", "Graph"}
    for r in rows:
        assert r.split("|")[3].strip().startswith(f"{TIME_UNIT},")
    assert any(f"({TIME_UNIT})" in r.split("|")[4] for r in rows)


def test_report_figures_are_print_quality_and_vector(tmp_path):
    writer = FigureWriter(OneSeed(), tmp_path)
    block = writer.total_time("hip", "execution")
    png = tmp_path / block.path
    with Image.open(png) as image:
        assert min(image.info["dpi"]) >= 149.5
    svg = png.with_suffix(".svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
