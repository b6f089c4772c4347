"""The approach section's figures (``report.approach``): the learning curves with their seed
bands, the stop gaps of both approaches, and the step choices near the ball."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure as MplFigure

from biped_cli.learning.approach import ApproachTask, rule_action
from biped_cli.outputs.plots import save_figure
from biped_cli.report.doc import Figure

CURVE_FIG = "fig_ch8_approach_learning.png"
GAP_FIG = "fig_ch8_approach_gaps.png"
DECISION_FIG = "fig_ch8_approach_steps.png"
SMOOTH = 5  # episodes in the learning curves' moving mean


def _smooth(y: np.ndarray) -> np.ndarray:
    """A trailing moving mean over ``SMOOTH`` episodes (shorter at the start)."""
    c = np.cumsum(np.insert(y, 0, 0.0, axis=-1), axis=-1)
    k = np.arange(1, y.shape[-1] + 1)
    lo = np.maximum(k - SMOOTH, 0)
    return (c[..., k] - c[..., lo]) / (k - lo)


def curve_figure(cv: dict, out: Path, rule_rewards: list[float]) -> Figure:
    """Reward and decisions per episode: the learning phase (median over seeds, min-max band),
    then the execution phase's walk, and the hand rule's reward on the same balls."""
    fig = MplFigure(figsize=(9.0, 3.8), layout="constrained")
    n, seeds = cv["episodes"], cv["seeds"]
    x = np.arange(1, n + 1)
    for i, (col, name) in enumerate(((1, "reward"), (0, "decisions per episode"))):
        ax = fig.add_subplot(1, 2, i + 1)
        y = _smooth(cv["learning"][:, :, col])
        ax.fill_between(x, y.min(axis=0), y.max(axis=0), alpha=0.25, color="C0",
                        label=f"learning: min–max over {len(seeds)} seeds")
        ax.plot(x, np.median(y, axis=0), color="C0", label="learning: median")
        ex = cv["execution"][:, col]
        at = n + max(2, n // 10)
        ax.errorbar([at], [np.median(ex)], yerr=[[np.median(ex) - ex.min()],
                                                 [ex.max() - np.median(ex)]],
                    fmt="s", color="C3", capsize=4, label="execution (the walk)")
        if col == 1 and rule_rewards:
            ax.axhline(float(np.mean(rule_rewards)), color="0.4", ls="--",
                       label="hand rule, same balls")
        ax.set_xlabel("episode")
        ax.set_ylabel(name + ("" if col == 0 else ", mean over the balls"))
        if i == 0:
            ax.legend(fontsize=7, loc="lower right")
    path = out / CURVE_FIG
    save_figure(fig, path)
    return Figure(CURVE_FIG, f"The approach's learning curves: each seed's mean over its "
                  f"{cv['walks'] // max(len(seeds), 1)} ball(s) per episode, as a "
                  f"{SMOOTH}-episode moving mean; the band is the spread over seeds "
                  f"{', '.join(map(str, seeds))}. Right of the curve: the execution phase (the "
                  "walk on the table's optimal actions), median and range over seeds.")


def gap_figure(learned: list[dict], rule: list[dict], out: Path, tol: float, on_aim) -> Figure:
    """The stop gap against the ball's distance, both approaches; misses marked."""
    fig = MplFigure(figsize=(7.5, 4.0), layout="constrained")
    ax = fig.add_subplot()
    aim = learned[0]["stop_aim_m"]
    ax.axhspan(aim - tol, aim + tol, color="green", alpha=0.15, label=f"aim ± {tol} m")
    far = max(math.hypot(*w["ball_xy_m"]) for w in learned + rule)
    for walks, name, marker, colour, side in ((rule, "hand rule", "x", "0.3", -1),
                                              (learned, "learned", "o", "C0", 1)):
        # the two approaches of one ball a little apart, so neither hides the other
        d = [math.hypot(*w["ball_xy_m"]) + side * 0.006 * far for w in walks]
        g = [w["stop_gap_m"] for w in walks]
        ax.scatter(d, g, marker=marker, color=colour, label=f"{name} ({len(walks)} walks)",
                   alpha=0.8, zorder=3)
        bad = [(a, b) for a, b, w in zip(d, g, walks) if not on_aim(w)]
        if bad:
            ax.scatter(*zip(*bad), s=120, facecolors="none", edgecolors="C3", zorder=4,
                       label=f"{name}: off the aim, fell or ball touched ({len(bad)})")
    ax.set_xlabel("ball centre's distance from the start (m)")
    ax.set_ylabel("stop gap, toe to ball surface (m)")
    ax.legend(fontsize=7)
    save_figure(fig, out / GAP_FIG)
    return Figure(GAP_FIG, "Stop gaps of the learned approach and of the hand rule on the same "
                  "held-out balls and seeds (simulator truth; the rule drawn a little left of "
                  "its ball, the learned a little right); circled: a walk that missed the bar.")


def decision_figure(learned: list[dict], rule: list[dict], task: ApproachTask, out: Path,
                    near_m: float) -> Figure:
    """What was chosen at each touchdown near the ball: the learned tables' step lengths (0 =
    stop) against the robot's estimate of the distance left, beside the hand rule's steps."""
    fig = MplFigure(figsize=(7.5, 4.2), layout="constrained")
    ax = fig.add_subplot()
    value = {task.label(a): task.step_m(a) for a in range(task.n_actions)}
    pts = [(d["remaining_m"], value.get(d["action"], np.nan)) for w in learned
           for d in w.get("approach_decisions", []) if d["remaining_m"] <= near_m]
    if pts:
        rng = np.random.default_rng(0)  # jitter only, so equal choices do not hide each other
        x, y = np.array(pts).T
        ax.scatter(x, y + rng.uniform(-0.004, 0.004, len(y)), s=18, color="C0", alpha=0.6,
                   label=f"learned: chosen step (0 = stop), {len(pts)} touchdowns")
    r_pts = []
    for w in rule:
        left = [g for g in w.get("approach_remaining_m", []) if g <= near_m]
        r_pts += [(a, a - b) for a, b in zip(left, left[1:])] + ([(left[-1], 0.0)] if left
                                                                else [])
    if r_pts:
        ax.scatter(*zip(*r_pts), marker="x", color="0.3", s=22,
                   label=f"hand rule: its step's progress (0 = its stop), {len(r_pts)}")
    grid = np.linspace(min(-0.1, *(p[0] for p in pts + r_pts)) if pts or r_pts else -0.1,
                       near_m, 200)
    ax.step(grid, [value[task.label(rule_action(task, float(g)))] for g in grid], where="mid",
            color="C2", lw=1, label="`rule_action`: the rule in the task's actions")
    ax.set_xlabel("robot's estimate of the distance left to the stop aim (m)")
    ax.set_ylabel("next step (m)")
    ax.legend(fontsize=7)
    save_figure(fig, out / DECISION_FIG)
    return Figure(DECISION_FIG, f"What physics decided: within {near_m} m of the aim, the step "
                  "length each learned table chose at each touchdown (0: stop), against the "
                  "robot's own estimate of the distance left; the hand rule's steps on the same "
                  "balls (how far its estimate dropped from one touchdown to the next), and "
                  "`rule_action`.")
