"""Ours beside theirs: every number of the thesis's chapter 9 (digest §6) against our runs.

For each published value we compute the same measurement on every seed and report the median,
the 95 % bootstrap interval of that median, and the central 95 % range of the seeds (lowest and
highest observed quantiles, so its ends are values some seed produced). The thesis shows one run
per setting, so the question "does their number hold?" is whether one run of ours could
plausibly have printed it: a single value holds if it lies in the seeds' 95 % range, widened by
half a unit of the last digit the thesis printed; a range the thesis gives holds if it overlaps
that range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import yaml

from biped_cli.assets import asset_path
from biped_cli.experiments.forgetting import episodes_to_converge
from biped_cli.report.data import ResultSet, bootstrap_band, spread_band
from biped_cli.report.fmt import fmt

LEARNING_STRIDES = 200  # learning runs of fewer strides replay the same draws (a prefix)


def thesis_values() -> list[dict]:
    """The published values (biped_cli/data/thesis_values.yaml), Table 9.13 expanded."""
    text = asset_path("thesis_values.yaml").read_text("utf-8")
    data = yaml.safe_load(text)
    values = list(data["values"])
    t913 = data["table_9_13"]
    for joint in (j for j in t913 if j != "source"):  # the joints Table 9.13 lists
        for ep, v in enumerate(t913[joint], start=1):
            values.append(
                {
                    "source": t913["source"],
                    "what": f"{joint}, iterations in episode {ep}",
                    "metric": "episode",
                    "column": "iterations",
                    "joint": joint,
                    "episode": ep,
                    "value": v,
                }
            )
    return values


def _learning(rs: ResultSet, joint: str, column: str) -> np.ndarray:
    return rs.matrix(joint, "learning", LEARNING_STRIDES, column)


def _episode(rs: ResultSet, v: dict) -> np.ndarray:
    m = _learning(rs, v["joint"], v["column"])
    return m[:, v["episode"] - 1] if m.shape[1] >= v["episode"] else np.array([])


def _pooled_episode(rs: ResultSet, v: dict) -> np.ndarray:
    parts = [_episode(rs, {**v, "joint": j}) for j in rs.config.joints]
    return np.concatenate(parts) if parts else np.array([])


def _settled(rs: ResultSet, v: dict) -> np.ndarray:
    m = _learning(rs, v["joint"], "iterations")
    return np.median(m[:, 10:], axis=1) if m.shape[1] > 10 and len(m) else np.array([])


def _settle_episode(rs: ResultSet, v: dict) -> np.ndarray:
    m = _learning(rs, v["joint"], "iterations")
    d = rs.design
    minimum = rs.config.joints[v["joint"]].states - 2
    out = [episodes_to_converge(row, minimum, d.window, d.slack) for row in m]
    return np.array([len(row) + 1 if e is None else e for e, row in zip(out, m)], dtype=float)


def _learning_extreme(fn):
    def metric(rs: ResultSet, v: dict) -> np.ndarray:
        m = _learning(rs, v["joint"], "iterations")
        return fn(m, axis=1) if len(m) else np.array([])

    return metric


def _execution_extreme(fn):
    def metric(rs: ResultSet, v: dict) -> np.ndarray:
        per_seed: dict[int, list[float]] = {}
        for n in rs.strides(v["joint"], "execution"):
            for run, row in zip(
                rs.select(v["joint"], "execution", n),
                rs.matrix(v["joint"], "execution", n, "iterations"),
            ):
                per_seed.setdefault(run.seed, []).append(fn(row))
        return np.array([fn(vals) for _, vals in sorted(per_seed.items())], dtype=float)

    return metric


def _q(rs: ResultSet, v: dict) -> np.ndarray:
    out = []
    for run in rs.select(v["joint"], "learning", LEARNING_STRIDES):
        q = rs.q_of(run)
        if q is not None and q.shape[0] >= v["episode"]:
            out.append(q[v["episode"] - 1, v["state"] - 1, v["action"] - 1])
    return np.array(out, dtype=float)


def _time_ratio(rs: ResultSet, v: dict) -> np.ndarray:
    learn = rs.matrix(v["joint"], "learning", v["strides"], "total_time_s")
    execute = rs.matrix(v["joint"], "execution", v["strides"], "total_time_s")
    if len(learn) != len(execute) or not len(learn):
        return np.array([])
    return execute.sum(axis=1) / learn.sum(axis=1)


METRICS = {
    "episode": _episode,
    "pooled_episode": _pooled_episode,
    "settled": _settled,
    "settle_episode": _settle_episode,
    "learning_max": _learning_extreme(np.max),
    "learning_min": _learning_extreme(np.min),
    "execution_min": _execution_extreme(np.min),
    "execution_max": _execution_extreme(np.max),
    "q": _q,
    "time_ratio": _time_ratio,
}


@dataclass(frozen=True)
class Row:
    """One published number beside ours."""

    source: str
    what: str
    theirs: str
    n: int
    median: float | None
    ci: tuple[float, float] | None  # bootstrap 95 % interval of our median
    band: tuple[float, float] | None  # central 95 % of our seeds
    holds: bool | None  # None: no runs to compare with

    @property
    def verdict(self) -> str:
        """yes / no / n/a, as printed."""
        return {True: "yes", False: "no", None: "n/a"}[self.holds]


def _theirs(v: dict) -> str:
    if "range" in v:
        return f"{fmt(v['range'][0])}–{fmt(v['range'][1])}"
    return fmt(v["value"])


def printed_precision(value: float) -> float:
    """Half a unit in the last digit the thesis printed (3.715767 -> 5e-7; 21 -> 0)."""
    text = repr(float(value))
    if "e" in text or float(value).is_integer():
        return 0.0 if float(value).is_integer() else 1e-12
    return 0.5 * 10.0 ** -len(text.split(".")[1])


def compare_one(rs: ResultSet, v: dict) -> Row:
    """Our measurement of one published value, and whether theirs holds."""
    ours = METRICS[v["metric"]](rs, v)
    ours = ours[~np.isnan(ours)] if len(ours) else ours
    if not len(ours):
        return Row(v["source"], v["what"], _theirs(v), 0, None, None, None, None)
    ci = bootstrap_band(ours[:, None])
    spread = spread_band(ours[:, None])
    lo, hi = float(spread.low[0]), float(spread.high[0])
    if "range" in v:
        a, b = v["range"]
        holds = a <= hi and lo <= b
    else:
        tol = printed_precision(v["value"])
        holds = lo - tol <= v["value"] <= hi + tol
    return Row(
        v["source"],
        v["what"],
        _theirs(v),
        len(ours),
        float(spread.median[0]),
        (float(ci.low[0]), float(ci.high[0])),
        (lo, hi),
        bool(holds),
    )


def compare(rs: ResultSet) -> list[Row]:
    """Every published value beside ours, in the data file's order."""
    return [compare_one(rs, v) for v in thesis_values()]
