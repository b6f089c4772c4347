"""The forgetting study: does the thesis's "forgetting mechanism" help?

Three agent variants (``agent.variant``): ``thesis`` (epsilon reset every episode and decayed
per step, the thesis's "forgetting"), ``standard`` (constant epsilon, random ties) and
``value-decay`` (Q <- value_decay * Q between episodes, the forgetting of Yen & Hickey 2004).
Three scenarios: ``static`` (the thesis's task), and two dynamic ones in which the goal moves at
a given episode (``task.goal``, ``task.goal_shift``), so that what was learned before is
outdated: ``goal-nearer`` (from the last grid state to the middle one: the new goal lies on the
learned path) and ``goal-farther`` (from the middle state to the last: the states past the old
goal are unknown, and the learned values around the old goal mislead).

Measure: iterations-to-converge. A run has *converged* at the first episode e (counted from the
scenario's last goal change: episode 1, or the shift episode) such that episodes e..e+W-1 all
take at most ``min_iterations + slack`` counted steps, where ``min_iterations`` is the fewest
possible for the active goal (goal index - 1; 19 for the thesis grid) and slack = 6 makes the
thesis grid's bound 25, the top of the thesis's "settled" range 21-25 (9.4.3). Runs that never
converge get the number of episodes left plus one (censored), and are counted separately.
Two more measures over the same episodes: the mean iterations of the first W episodes (the
immediate cost of a new or changed task: what outdated knowledge costs) and the mean iterations
per episode (the cost of exploration once converged). Variants are compared pairwise per
scenario and measure with a two-sided Mann-Whitney U test, Holm-corrected over all tests.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass

import numpy as np

from biped_cli.config import AGENT_VARIANTS, Config, final_goal, validate

SCENARIOS = ("static", "goal-nearer", "goal-farther")
SCENARIO_NOTES = {
    "goal-nearer": "the new goal lies on the learned path",
    "goal-farther": "the states past the old goal are unknown and the old values mislead",
}
MEASURES = {
    "converge": "episodes to converge",
    "early": "mean iterations of the first episodes",
    "mean": "mean iterations per episode",
}


@dataclass(frozen=True)
class StudyDesign:
    """What the forgetting study runs and how it judges convergence."""

    joint: str = "hip"
    episodes: int = 200
    shift_episode: int = 101  # dynamic: the goal moves here (100 episodes before, 100 after)
    middle_goal: int = 11  # 1-based grid state: the middle of the 21-state grid
    variants: tuple[str, ...] = AGENT_VARIANTS
    scenarios: tuple[str, ...] = SCENARIOS
    window: int = 5
    slack: int = 6
    alpha: float = 0.05

    def goals(self, scenario: str, n_states: int) -> tuple[int | None, tuple[int, int] | None]:
        """(``task.goal``, ``task.goal_shift``) of a scenario, 1-based states."""
        if scenario == "static":
            return None, None
        if scenario == "goal-nearer":
            return None, (self.shift_episode, self.middle_goal)
        if scenario == "goal-farther":
            return self.middle_goal, (self.shift_episode, n_states)
        raise ValueError(f"unknown scenario {scenario!r}; choose one of {', '.join(SCENARIOS)}")

    def measured(self, scenario: str, n_states: int) -> tuple[int, int]:
        """(first episode measured, 1-based goal then): from episode 1 or from the shift."""
        goal, shift = self.goals(scenario, n_states)
        return (1, goal or n_states) if shift is None else shift

    def title(self, scenario: str, n_states: int) -> str:
        """A scenario in words, for figures and the report."""
        goal, shift = self.goals(scenario, n_states)
        if shift is None:
            return f"{scenario} (the thesis task)"
        return f"{scenario}: goal {goal or n_states} -> {shift[1]} at episode {shift[0]}"


def study_config(config: Config, design: StudyDesign, variant: str, scenario: str) -> Config:
    """``config`` with the variant and the scenario's goals set, on the grid backend.

    The study is about the agent: on this robot the physics backend reaches every commanded
    grid state without a fall (README, "Physics"), so its learning records equal the grid's,
    and the grid runs the study's runs about a thousand times faster. Execution starts are
    kept below the final goal.
    """
    n_states = config.joints[design.joint].states
    goal, shift = design.goals(scenario, n_states)
    task = dataclasses.replace(config.task, goal=goal, goal_shift=shift)
    final = final_goal(task, n_states)
    lo, hi = task.execution_start
    task = dataclasses.replace(task, execution_start=(min(lo, final - 1), min(hi, final - 1)))
    agent = dataclasses.replace(config.agent, variant=variant)
    run = dataclasses.replace(config.run, backend="grid")
    return validate(dataclasses.replace(config, agent=agent, task=task, run=run))


def episodes_to_converge(
    iterations: np.ndarray, min_iterations: int, window: int, slack: int
) -> int | None:
    """1-based episode at which ``iterations`` has converged (see module doc), or None."""
    ok = np.asarray(iterations) <= min_iterations + slack
    if len(ok) < window:
        return None
    runs = np.convolve(ok.astype(int), np.ones(window, dtype=int), mode="valid")
    hits = np.flatnonzero(runs == window)
    return int(hits[0]) + 1 if len(hits) else None


def convergence(
    iterations: np.ndarray, goal_index_1based: int, start_episode: int, design: StudyDesign
) -> tuple[int, bool]:
    """(episodes to converge counted from ``start_episode``, converged?) for one run."""
    tail = np.asarray(iterations)[start_episode - 1 :]
    found = episodes_to_converge(tail, goal_index_1based - 2, design.window, design.slack)
    if found is None:
        return len(tail) + 1, False
    return found, True


def run_measures(
    iterations: np.ndarray, n_states: int, scenario: str, design: StudyDesign
) -> tuple[dict[str, float], bool]:
    """The study's measures of one run (static: from episode 1; dynamic: from the shift)."""
    start, goal = design.measured(scenario, n_states)
    episodes, converged = convergence(iterations, goal, start, design)
    it = np.asarray(iterations)[start - 1 :]
    early = float(np.mean(it[: design.window]))
    return {"converge": float(episodes), "early": early, "mean": float(np.mean(it))}, converged


@dataclass(frozen=True)
class Comparison:
    """One pairwise test between two variants in one scenario, on one measure."""

    measure: str
    scenario: str
    a: str
    b: str
    median_a: float
    median_b: float
    u: float
    p: float
    p_holm: float
    significant: bool


def holm(pvalues: list[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values, in the input order."""
    m = len(pvalues)
    order = sorted(range(m), key=lambda i: pvalues[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        adjusted[i] = running
    return adjusted


def compare_variants(
    measures: dict[tuple[str, str, str], list[float]], design: StudyDesign
) -> list[Comparison]:
    """Two-sided Mann-Whitney U between every pair of variants per measure and scenario.

    ``measures[(measure, variant, scenario)]`` holds one value per seed; Holm over all tests.
    """
    from scipy.stats import mannwhitneyu

    raw = []
    for measure in MEASURES:
        for scenario in design.scenarios:
            for a, b in itertools.combinations(design.variants, 2):
                xa = measures.get((measure, a, scenario), [])
                xb = measures.get((measure, b, scenario), [])
                if len(xa) < 2 or len(xb) < 2:
                    continue
                if len(set(xa) | set(xb)) == 1:  # identical samples: no evidence either way
                    u, p = len(xa) * len(xb) / 2, 1.0
                else:
                    res = mannwhitneyu(xa, xb, alternative="two-sided")
                    u, p = float(res.statistic), float(res.pvalue)
                raw.append(
                    (measure, scenario, a, b, float(np.median(xa)), float(np.median(xb)), u, p)
                )
    adjusted = holm([r[-1] for r in raw])
    return [
        Comparison(*r, p_holm=adj, significant=adj < design.alpha) for r, adj in zip(raw, adjusted)
    ]
