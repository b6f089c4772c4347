"""The thesis's chapter-9 figures, regenerated from our run records (Agg, written atomically).

With several seeds every curve is the median over seeds with a shaded 95 % bootstrap band of
that median; with one seed it is that run's line. One function per kind of figure, parametrized
by joint and phase (joints are data). Time figures (9.16-9.21, 9.30) use the workbooks' unit on a
log axis limited to the typical values, outliers marked on its edge (``outputs.plots.time_axis``);
their captions say so. Every figure is written as PNG (150 dpi) and SVG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure as MplFigure

from biped_cli.experiments.forgetting import StudyDesign
from biped_cli.outputs.plots import TIME_SCALE_NOTE, save_figure, time_axis
from biped_cli.outputs.workbooks import TIME_UNIT
from biped_cli.report.data import ResultSet, bootstrap_band
from biped_cli.report.doc import Figure

PHASE_COLOR = {"learning": "tab:blue", "execution": "tab:red"}
JOINT_COLOR = {"hip": "tab:blue", "knee": "tab:green", "ankle": "tab:orange"}
VARIANT_COLOR = {"thesis": "tab:blue", "standard": "tab:gray", "value-decay": "tab:purple"}

# thesis figure numbers: (joint, phase) -> figure
TIME_FIGS = {
    ("hip", "learning"): "9.16",
    ("hip", "execution"): "9.17",
    ("knee", "learning"): "9.18",
    ("knee", "execution"): "9.19",
    ("ankle", "learning"): "9.20",
    ("ankle", "execution"): "9.21",
}
REWARD_FIGS = {
    ("hip", "learning"): "9.23",
    ("hip", "execution"): "9.24",
    ("knee", "learning"): "9.25",
    ("knee", "execution"): "9.26",
    ("ankle", "learning"): "9.27",
    ("ankle", "execution"): "9.28",
}
ITER_FIGS = {"hip": "9.13", "knee": "9.14", "ankle": "9.15"}


def band_line(
    ax, values: np.ndarray, label: str, color: str, scale: float = 1.0, style: str = "-"
) -> tuple[np.ndarray, np.ndarray] | None:
    """Median over seeds (rows) as a line, its 95 % bootstrap band shaded; the line's (x, y)."""
    if not len(values):
        return None
    b = bootstrap_band(values * scale)
    x = np.arange(1, values.shape[1] + 1)
    n = f" (median of {b.n})" if b.n > 1 else ""
    ax.plot(x, b.median, style, color=color, linewidth=1.3, label=label + n)
    if b.n > 1:
        ax.fill_between(x, b.low, b.high, color=color, alpha=0.25, linewidth=0)
    return x, b.median


def _panels(count: int, title: str) -> tuple[MplFigure, list]:
    cols = min(3, max(1, count))
    rows = max(1, -(-count // cols))
    fig = MplFigure(figsize=(4.2 * cols, 3.1 * rows + 0.5), layout="constrained")
    axes = [fig.add_subplot(rows, cols, i + 1) for i in range(count)]
    fig.suptitle(title)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig, axes


class FigureWriter:
    """Writes figures into ``out/figures`` and returns report blocks pointing at them."""

    def __init__(self, rs: ResultSet, out: Path) -> None:
        self.rs = rs
        self.out = Path(out)
        (self.out / "figures").mkdir(parents=True, exist_ok=True)

    def _save(self, fig: MplFigure, name: str, caption: str) -> Figure:
        rel = f"figures/{name}.png"
        save_figure(fig, self.out / rel, vector=True)
        return Figure(rel, caption)

    def iterations(self, joint: str) -> Figure | None:
        """Figs 9.13-9.15: iterations vs episodes, learning and execution, a panel per N."""
        strides = sorted(
            set(self.rs.strides(joint, "learning")) | set(self.rs.strides(joint, "execution"))
        )
        if not strides:
            return None
        num = ITER_FIGS.get(joint, "9.13-9.15")
        fig, axes = _panels(len(strides), f"{joint.capitalize()}: iterations per episode")
        for ax, n in zip(axes, strides):
            for phase in ("learning", "execution"):
                band_line(
                    ax, self.rs.matrix(joint, phase, n, "iterations"), phase, PHASE_COLOR[phase]
                )
            ax.set_title(f"{n} strides")
            ax.set_xlabel("Episode")
            ax.set_ylabel("Iterations")
        axes[0].legend(fontsize=7)
        return self._save(
            fig,
            f"fig_{num.replace('.', '_')}_{joint}_iterations",
            f"Fig. {num} (ours): {joint} iterations vs episodes, learning and "
            "execution, per stride count",
        )

    def total_time(self, joint: str, phase: str) -> Figure | None:
        """Figs 9.16-9.21: total time per episode, a panel per stride count."""
        strides = self.rs.strides(joint, phase)
        if not strides:
            return None
        num = TIME_FIGS.get((joint, phase), "9.16-9.21")
        fig, axes = _panels(len(strides), f"{joint.capitalize()} {phase}: total time per episode")
        for ax, n in zip(axes, strides):
            color = PHASE_COLOR[phase]
            times = self.rs.matrix(joint, phase, n, "total_time_s")
            line = band_line(ax, times, "total time", color)
            time_axis(ax, [line] if line else [], color=color)
            ax.set_title(f"{n} strides")
            ax.set_xlabel("Episode")
            ax.set_ylabel(f"Total time ({TIME_UNIT})")
        return self._save(
            fig,
            f"fig_{num.replace('.', '_')}_{joint}_{phase}_time",
            f"Fig. {num} (ours): {joint} {phase}, total time vs episodes "
            f"(wall clock of our Python loop, not MATLAB's); {TIME_SCALE_NOTE}",
        )

    def random_values(self, strides: int = 200) -> Figure | None:
        """Fig 9.22: mean random value per episode of the three joints' learning runs."""
        joints = [j for j in self.rs.config.joints if strides in self.rs.strides(j, "learning")]
        if not joints:
            return None
        fig, (ax,) = _panels(1, f"Mean random value per episode, learning, {strides} strides")
        for j in joints:
            band_line(
                ax,
                self.rs.matrix(j, "learning", strides, "mean_random"),
                j,
                JOINT_COLOR.get(j, "k"),
            )
        ax.set_xlabel("Episode")
        ax.set_ylabel("Mean random value")
        ax.legend(fontsize=7)
        return self._save(
            fig,
            "fig_9_22_random_values",
            "Fig. 9.22 (ours): random values over the episodes, all joints",
        )

    def reward(self, joint: str, phase: str) -> Figure | None:
        """Figs 9.23-9.28: mean random value and total reward per episode, a panel per N."""
        strides = self.rs.strides(joint, phase)
        if not strides:
            return None
        num = REWARD_FIGS.get((joint, phase), "9.23-9.28")
        fig, axes = _panels(
            len(strides), f"{joint.capitalize()} {phase}: mean random value and total reward"
        )
        for ax, n in zip(axes, strides):
            band_line(ax, self.rs.matrix(joint, phase, n, "mean_random"), "mean random", "m")
            band_line(
                ax, self.rs.matrix(joint, phase, n, "total_reward"), "total reward", "b", style="--"
            )
            ax.set_title(f"{n} strides")
            ax.set_xlabel("Episode")
            ax.set_ylabel("Value")
        axes[0].legend(fontsize=7)
        return self._save(
            fig,
            f"fig_{num.replace('.', '_')}_{joint}_{phase}_reward",
            f"Fig. {num} (ours): {joint} {phase}, mean random value and total reward vs episodes",
        )

    def combined(
        self, column: str, num: str, ylabel: str, time: bool = False, strides: int = 200
    ) -> Figure | None:
        """Figs 9.29 / 9.30: all joints, learning and execution side by side (9.30: ``time``)."""
        joints = list(self.rs.config.joints)
        if not any(
            strides in self.rs.strides(j, p) for j in joints for p in ("learning", "execution")
        ):
            return None
        fig, axes = _panels(2, f"All joints, {strides} strides: {ylabel.lower()}")
        for ax, phase in zip(axes, ("learning", "execution")):
            lines = [
                band_line(ax, self.rs.matrix(j, phase, strides, column), j, JOINT_COLOR.get(j, "k"))
                for j in joints
            ]
            if time:
                time_axis(ax, [line for line in lines if line is not None])
            ax.set_title(phase)
            ax.set_xlabel("Episode")
            ax.set_ylabel(ylabel)
            if any(line is not None for line in lines):  # a phase with no runs has no legend
                ax.legend(fontsize=7)
        return self._save(
            fig,
            f"fig_{num.replace('.', '_')}_combined_{column}",
            f"Fig. {num} (ours): {ylabel.lower()} of all joints, learning and execution"
            + (f"; {TIME_SCALE_NOTE}" if time else ""),
        )

    def forgetting(self, design: StudyDesign) -> Figure | None:
        """Learning curves of the agent variants, one panel per scenario."""
        cells = {
            (v, s): self.rs.matrix(design.joint, "learning", design.episodes, "iterations", v, s)
            for v in design.variants
            for s in design.scenarios
        }
        if not any(len(m) for m in cells.values()):
            return None
        fig, axes = _panels(
            len(design.scenarios),
            f"Forgetting study: {design.joint} learning curves by agent variant",
        )
        for ax, scenario in zip(axes, design.scenarios):
            drawn = [band_line(ax, cells[(v, scenario)], v, VARIANT_COLOR.get(v, "k"))
                     for v in design.variants]
            n_states = self.rs.config.joints[design.joint].states
            if design.goals(scenario, n_states)[1] is not None:
                ax.axvline(design.shift_episode, color="k", linestyle=":", linewidth=1)
            ax.set_title(design.title(scenario, n_states), fontsize=9)
            ax.set_xlabel("Episode")
            ax.set_ylabel("Iterations")
            if any(d is not None for d in drawn):  # a scenario with no runs has no legend
                ax.legend(fontsize=7)
        return self._save(
            fig,
            "fig_forgetting_learning_curves",
            "Forgetting study: median iterations per episode with 95 % bootstrap "
            "bands, per agent variant and scenario",
        )
