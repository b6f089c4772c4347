"""The three plots of every run (App. D), rendered from the episode records as PNG."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from biped_cli.atomic import atomic_path
from biped_cli.learning.records import RunRecords

PLOT_FILES = {
    "iterations": "iterations.png",
    "random_reward": "random_reward.png",
    "total_time": "total_time.png",
}


def save_figure(fig: Figure, path: Path, dpi: int = 110) -> None:
    """Render ``fig`` with the Agg backend and write it atomically as PNG."""
    FigureCanvasAgg(fig)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi, bbox_inches="tight")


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

    fig, ax = _axes(f"{label}: total time per episode", "Total time (ms)")
    ax.plot(x, ep["total_time_s"] * 1e3, "o-", color="r", markersize=3, linewidth=1)
    save_figure(fig, paths["total_time"])
    return paths
