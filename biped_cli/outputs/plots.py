"""The three plots of every run (App. D), rendered from the episode records as PNG.

Wall-clock times are plotted in the workbooks' unit (``TIME_UNIT``) on a log axis limited to the
typical values (``time_axis``): one slow episode (a garbage collection, a busy machine) would
otherwise squash every other point against zero on a linear axis.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import rcParams
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from biped_cli.atomic import atomic_path
from biped_cli.learning.records import RunRecords
from biped_cli.outputs.workbooks import TIME_UNIT

PLOT_FILES = {
    "iterations": "iterations.png",
    "random_reward": "random_reward.png",
    "total_time": "total_time.png",
}


DPI = 150  # print quality; the report also writes every figure as SVG
PNG_OPTIONS = {"compress_level": 3}  # zlib level: a quarter faster than 6, files ~15 % bigger
TYPICAL_PERCENTILES = (5, 95)
TIME_SCALE_NOTE = (
    f"time in {TIME_UNIT} on a log axis limited to the {TYPICAL_PERCENTILES[0]}th-"
    f"{TYPICAL_PERCENTILES[1]}th percentiles of the plotted values (padded); values beyond it "
    "are marked with triangles on the axis edge"
)


def save_figure(fig: Figure, path: Path, dpi: int = DPI, vector: bool = False) -> None:
    """Render ``fig`` with Agg and write it atomically as PNG (and as SVG next to it).

    Both are cropped to the figure's tight bounding box, measured once: finding it takes as
    long as drawing a many-panel figure, and savefig(bbox_inches="tight") would find it anew
    for each format (the PNG is the same pixels; the SVG's box differs by under 0.1 pt).
    The layout is done once too, by that measuring draw: with a layout engine set, savefig
    draws the whole figure once more before the real draw only to lay it out again (the PNG
    is the same bytes; the SVG gets the PNG's layout rather than one redone at 72 dpi).
    """
    FigureCanvasAgg(fig)
    shown_dpi, fig.dpi = fig.dpi, dpi  # measure at the PNG's resolution, as savefig would
    try:
        fig.draw_without_rendering()
        box = fig.get_tightbbox(fig.canvas.get_renderer()).padded(rcParams["savefig.pad_inches"])
    finally:
        fig.dpi = shown_dpi
    engine = fig.get_layout_engine()
    fig.set_layout_engine(None)  # (rcParams leave figures without one: None sets none)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png", dpi=dpi, bbox_inches=box, pil_kwargs=PNG_OPTIONS)
        if vector:
            with atomic_path(path.with_suffix(".svg")) as tmp:
                fig.savefig(tmp, format="svg", bbox_inches=box)
    finally:
        fig.set_layout_engine(engine)


def time_limits(values: np.ndarray) -> tuple[float, float] | None:
    """Log-axis limits around the typical positive values: their percentile range, padded.

    The padding (15 % of the range's decades each side, at least a factor of 1.4) keeps the
    values between the percentiles inside the middle 80 % of the axis.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if not len(v):
        return None
    lo, hi = np.log10(np.percentile(v, TYPICAL_PERCENTILES))
    pad = max(0.15 * (hi - lo), 0.15)
    return 10 ** (lo - pad), 10 ** (hi + pad)


def time_axis(ax, lines: list[tuple[np.ndarray, np.ndarray]], color: str = "k") -> None:
    """Log y axis limited by ``time_limits`` of the lines' (x, y); outliers marked on its edge."""
    limits = time_limits(np.concatenate([y for _, y in lines])) if lines else None
    if limits is None:
        return
    ax.set_yscale("log")
    ax.set_ylim(*limits)
    for edge, marker, outside in ((limits[1], "^", np.greater), (limits[0], "v", np.less_equal)):
        xs = np.concatenate([np.asarray(x)[outside(y, edge)] for x, y in lines])
        if len(xs):
            ax.scatter(
                xs,
                np.full(len(xs), edge),
                marker=marker,
                s=28,
                color=color,
                clip_on=False,
                zorder=5,
                label=f"{len(xs)} beyond the axis",
            )


def _axes(title: str, ylabel: str):
    fig = Figure(figsize=(7.5, 4.2))
    ax = fig.add_subplot()
    ax.set_title(title)
    ax.set_xlabel("Episode (stride)")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def write_plots(records: RunRecords, folder: Path, label: str) -> dict[str, Path]:
    """Iterations, mean random + total reward, and total time vs episode; paths by kind."""
    ep = records.episodes
    x = ep["episode"]
    paths = {k: folder / name for k, name in PLOT_FILES.items()}

    fig, ax = _axes(f"{label}: iterations per episode", "Iterations (counted steps)")
    ax.plot(x, ep["iterations"], "o-", color="k", markersize=3, linewidth=1)
    save_figure(fig, paths["iterations"])

    fig, ax = _axes(f"{label}: mean random value and total reward", "Value (dimensionless)")
    ax.plot(x, ep["mean_random"], color="m", linewidth=2, label="Mean random value")
    ax.plot(x, ep["total_reward"], "b--", marker="*", markersize=4, label="Total reward")
    ax.legend(loc="upper left", ncols=2)
    save_figure(fig, paths["random_reward"])

    fig, ax = _axes(f"{label}: total time per episode", f"Total time ({TIME_UNIT}, log scale)")
    t = ep["total_time_s"].to_numpy(dtype=float)
    ax.plot(x, t, "o-", color="r", markersize=3, linewidth=1, label="total time")
    time_axis(ax, [(x.to_numpy(), t)], color="r")
    ax.legend(loc="upper right", fontsize=8)
    save_figure(fig, paths["total_time"])
    return paths
