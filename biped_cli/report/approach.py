"""Chapter 8 of the report, the approach to the ball learned (issue 17): from the run folders
of ``biped reproduce --study approach`` (or any ``biped walk --robot biped12 --approach
learned`` beside a ``--approach rule`` walk of the same ball and seed).

The thesis claims (4.3.1, 8.1, 10.1) that the biped *learns* to reach the ball. Here the claim
is put where physics can say no: the free walker's last steps, chosen by the thesis's Q-learning at
every touchdown, against the hand rule on the same held-out balls and seeds. The section gives
the learning curves (the learning phase's episodes, the execution phase's walk, seed bands),
the two approaches side by side, what the tables chose near the ball beside what the hand
rule did there, and a verdict that says what it rests on.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np

from biped_cli.learning.approach import ApproachTask, rule_action
from biped_cli.learning.records import DamagedRunError, RunRecords
from biped_cli.report import walk_record
from biped_cli.report.approach_figures import curve_figure, decision_figure, gap_figure
from biped_cli.report.doc import Block, Heading, Para, Table
from biped_cli.report.fmt import fixed

TOLERANCE_M = 0.05  # the bar: the stop gap within this of the aim
NEAR_M = 0.3  # decisions this close to the aim are "near the ball"


def split(walks: list[dict]) -> tuple[list[dict], list[dict]]:
    """The learned approach's walks, and the hand rule's walks of the same balls and seeds."""
    learned = [w for w in walks if w.get("approach") in ("learned", "reused")]
    keys = {_key(w) for w in learned}
    rule = [w for w in walks if w.get("approach") == "rule" and _key(w) in keys]
    return learned, rule


def _key(walk: dict) -> tuple:
    return walk.get("seed"), tuple(round(v, 3) for v in walk["ball_xy_m"])


def clean(walk: dict) -> bool:
    """Stopped standing in the band before an untouched ball."""
    lo, hi = walk.get("stop_band_m", (0.05, 0.30))
    return (walk["outcome"] == "reached" and not walk.get("falls") and lo <= walk["stop_gap_m"]
            <= hi and not walk.get("ball_touched")
            and walk.get("ball_moved_m", 0.0) <= walk_record.MOVED_M)


def on_aim(walk: dict) -> bool:
    """A clean stop within ``TOLERANCE_M`` of the aim (the issue's bar)."""
    return clean(walk) and abs(walk["stop_gap_m"] - walk["stop_aim_m"]) <= TOLERANCE_M


def reward(walk: dict, bin_m: float, rate: float) -> float:
    """What the approach task would have paid this walk's stop (0 unless clean)."""
    if not clean(walk):
        return 0.0
    return math.exp(-rate * abs(walk["stop_gap_m"] - walk["stop_aim_m"]) / bin_m)


def _episodes(walk: dict, phase: str) -> np.ndarray | None:
    """A learned walk's (iterations, reward) per episode of ``phase``, or None."""
    try:
        df = RunRecords.read_episodes(Path(walk["_folder"]) / f"approach-{phase}")
    except (DamagedRunError, OSError):
        return None
    return df[["iterations", "total_reward"]].to_numpy(dtype=float)


def curves(learned: list[dict]) -> dict | None:
    """Per seed, the mean over its balls of each learning episode's decisions and reward, and
    of the execution walk's; None when no walk kept its learning records."""
    by_seed: dict = {}
    for w in learned:
        ep, ex = _episodes(w, "learning"), _episodes(w, "execution")
        if ep is not None and ex is not None:
            by_seed.setdefault(w.get("seed"), []).append((ep, ex[0]))
    if not by_seed:
        return None
    n = Counter(len(ep) for runs in by_seed.values() for ep, _ in runs).most_common(1)[0][0]
    seeds = sorted(s for s, runs in by_seed.items() if any(len(ep) == n for ep, _ in runs))
    learning = np.array([np.mean([ep for ep, _ in by_seed[s] if len(ep) == n], axis=0)
                         for s in seeds])  # (seeds, episodes, 2)
    execution = np.array([np.mean([ex for ep, ex in by_seed[s] if len(ep) == n], axis=0)
                          for s in seeds])  # (seeds, 2)
    walks = sum(len(ep) == n for runs in by_seed.values() for ep, _ in runs)
    return {"seeds": seeds, "episodes": n, "learning": learning, "execution": execution,
            "walks": walks}


def _task(learned: list[dict]) -> ApproachTask:
    w = learned[0]
    return ApproachTask(bin_m=w.get("approach_bin_m", 0.04),
                        steps_m=tuple(w.get("approach_steps_m", ApproachTask().steps_m)))


def _row(name: str, walks: list[dict], seconds: list[float]) -> tuple[str, ...]:
    gaps = np.array([w["stop_gap_m"] for w in walks if clean(w)])
    n = len(walks)
    return (name, str(n), f"{sum(w['outcome'] == 'reached' for w in walks)}/{n}",
            str(sum(w.get("falls", 0) for w in walks)),
            f"{sum(not w.get('ball_touched') and w.get('ball_moved_m', 0.0) <= walk_record.MOVED_M for w in walks)}/{n}",  # noqa: E501
            f"{sum(on_aim(w) for w in walks)}/{n}",
            f"{fixed(gaps.mean(), 3)} ± {fixed(gaps.std(), 3)}" if gaps.size else "–",
            f"{fixed(float(np.median(seconds)), 0)} ({fixed(max(seconds), 0)})" if seconds
            else "–")


def near_choices(learned: list[dict], task: ApproachTask) -> tuple[Counter, int, int]:
    """The learned walks' choices within ``NEAR_M`` of the aim (by label), and how many of
    them ``rule_action`` would have made at the same estimate (of how many)."""
    picks, same, n = Counter(), 0, 0
    labels = [task.label(a) for a in range(task.n_actions)]
    for w in learned:
        for d in w.get("approach_decisions", []):
            if d["remaining_m"] <= NEAR_M:
                picks[d["action"]] += 1
                same += d["action"] == labels[rule_action(task, d["remaining_m"])]
                n += 1
    return picks, same, n


def rule_steps(rule: list[dict]) -> list[float]:
    """The hand rule's progress (m) over each of its steps that began within ``NEAR_M`` of
    the stop pose: the drop in its own estimate from one touchdown to the next."""
    out = []
    for w in rule:
        left = [g for g in w.get("approach_remaining_m", []) if g <= NEAR_M]
        out += [a - b for a, b in zip(left, left[1:])]
    return out


def _physics(learned: list[dict], rule: list[dict], task: ApproachTask) -> str:
    picks, same, n = near_choices(learned, task)
    chose = ", ".join(f"{k} ×{v}" for k, v in sorted(picks.items()))
    steps = rule_steps(rule)
    ruled = (f"the hand rule's own steps there advanced {fixed(float(np.median(steps)), 3)} m "
             f"(median; {fixed(min(steps), 3)}–{fixed(max(steps), 3)}) and its planner closed on "
             "the stop pose" if steps else "the hand rule's steps there were not recorded")
    return (f"within {NEAR_M} m of the aim the learned walks chose {chose or 'nothing'}; "
            f"`rule_action` (the rule in the task's actions) picks the same at {same} of those "
            f"{n} touchdowns; {ruled}")


def _verdict(learned: list[dict], rule: list[dict], task: ApproachTask, cv: dict | None
             ) -> Table:
    n = len(learned)
    good = sum(on_aim(w) for w in learned)
    bar = (n and good >= math.ceil(0.95 * n) and all(clean(w) for w in learned))
    word = "holds" if bar else ("partly" if good else "does not hold")
    start = learned[0].get("approach_start_m", task.start_m)
    why = [f"{word} on {n} walks ({len({w.get('seed') for w in learned})} seeds x "
           f"{len({_key(w)[1] for w in learned})} held-out balls): "
           f"{sum(clean(w) for w in learned)} clean stops, {good} within ±{TOLERANCE_M} m of "
           f"the aim, against the hand rule's {sum(on_aim(w) for w in rule)}/{len(rule)}",
           f"learned from a simulator reset to the hand-over touchdown ≤ {start} m before "
           "the aim (a labelled aid: each episode restarts there; no walk undoes a fall)",
           "the walk up to the hand-over is the free walker's own plan (sighting, turn, "
           "re-localization), not learned",
           _physics(learned, rule, task)]
    if cv is not None:
        first = float(cv["learning"][:, :5, 1].mean())
        last = float(cv["learning"][:, -5:, 1].mean())
        why.append(f"mean reward of the first 5 learning episodes {fixed(first, 2)}, of the "
                   f"last 5 {fixed(last, 2)}; the execution walk's "
                   f"{fixed(float(cv['execution'][:, 1].mean()), 2)}")
    measured = (f"{sum(w['outcome'] == 'reached' for w in learned)} of {n} learned walks "
                f"reached the ball, {sum(w.get('falls', 0) for w in learned)} fell")
    return Table(("thesis claim", "measured", "verdict"),
                 (("“reaching the object using the Reinforcement learning algorithm” "
                   "(4.3.1): the approach's last steps and the stop, learned per scenario on "
                   "the physics robot",
                   measured, "; ".join(why)),),
                 "The bar (issue 17): every walk reached, 0 falls, ball untouched, gap "
                 f"within ±{TOLERANCE_M} m of the aim on ≥ 95 % of the walks.")


def approach_blocks(walks: list[dict], out: Path) -> list[Block]:
    """The approach section, or nothing when no walk learned its approach."""
    learned, rule = split(walks)
    if not learned:
        return []
    task = _task(learned)
    rate = float(learned[0].get("approach_reward_rate", 0.99))
    cv = curves(learned)
    seconds = [w["approach_learning_s"] for w in learned if w.get("approach") == "learned"]
    header = ("approach", "walks", "reached", "falls", "ball untouched",
              f"gap within ±{TOLERANCE_M} m of the aim", "clean stops' gap (m)",
              "learning wall, median (max) (s)")
    episodes = sorted({w.get("approach_episodes") for w in learned})
    blocks: list[Block] = [
        Heading("The approach, learned (beyond the thesis: biped12)", 3),
        Para(f"{len(learned)} walks with the approach learned by the thesis's Q-learning "
             f"({', '.join(map(str, episodes))} learning episodes each, from an empty store) "
             f"and {len(rule)} walks of the same balls and seeds with the hand rule "
             "(`--approach rule`), vision and noisy sensors on both. States: the robot's own "
             f"estimate of the distance left to the stop aim, {task.bin_m} m bins; actions: "
             f"the next step's length ({', '.join(f'{s:.2f}' for s in task.steps_m)} m) or "
             "stop; reward exp(−α·|gap − aim|/bin) at a clean stop, else 0."),
        _verdict(learned, rule, task, cv),
        Table(header, (_row("hand rule", rule, []), _row("learned", learned, seconds)),
              "The learned approach against the hand rule on the same balls and seeds."),
    ]
    if cv is not None:
        blocks.append(curve_figure(cv, out, [reward(w, task.bin_m, rate) for w in rule]))
    blocks.append(gap_figure(learned, rule, out, TOLERANCE_M, on_aim))
    blocks.append(decision_figure(learned, rule, task, out, NEAR_M))
    return blocks
