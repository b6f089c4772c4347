"""The bounds every run is held to, decided from the configuration before any work starts.

An episode always ends: at the goal, at the thesis's epsilon floor (epsilon < epsilon_min, App.
D), or at ``task.max_steps``. A configuration in which nothing would end an episode is refused.
A run whose records could outgrow ``run.max_records`` rows, or whose workbooks could break
Excel's limits, is refused up front with one line naming the limit and how to lift it.
"""

from __future__ import annotations

import math

from biped_cli.errors import ConfigError

#: Excel's (and LibreOffice's) rows per sheet, and the sheets a workbook may usefully hold
#: (LibreOffice opens at most 10 000).
EXCEL_ROWS, MAX_SHEETS = 1_048_576, 10_000
MAX_STATES = 10_000  # grid states of one joint
MAX_STRIDES = 1_000_000


def epsilon_floor_steps(epsilon: float, decay: float, epsilon_min: float) -> int | None:
    """Counted steps after which epsilon falls below its floor (App. D), None if never."""
    if epsilon < epsilon_min:
        return 1
    if epsilon_min <= 0 or decay >= 1 or epsilon <= 0:
        return None
    return math.floor(math.log(epsilon_min / epsilon) / math.log(decay)) + 1


def stay_rule_steps(n_states: int, stay_limit: int | None, actions: tuple[int, ...]) -> int | None:
    """Most moves to the goal on the grid when the stay rule forces progress, None if it
    cannot: n - 1 advances, and at most stay_limit - 1 stays before each forced advance and
    before the first (an ordinary advance does not reset the counter, App. D)."""
    if stay_limit is None or max(actions, default=0) < 1:
        return None
    return (n_states - 1) + (stay_limit - 1) * n_states


def episode_step_cap(config, n_states: int) -> int:
    """The most counted steps of one learning episode under ``config``; ConfigError if none.

    ``task.max_steps`` and the epsilon floor end an episode whatever the backend. The stay
    rule bounds the grid only (a fall on physics is no stay), so it serves when neither of the
    two is set, and the runner then cuts episodes there.
    """
    a, t = config.agent, config.task
    decays = a.variant != "standard"  # the standard agent keeps epsilon constant
    floor = epsilon_floor_steps(a.epsilon, a.epsilon_decay, a.epsilon_min) if decays else None
    bounds = [b for b in (t.max_steps, floor) if b is not None]
    if not bounds:
        stay = stay_rule_steps(n_states, t.stay_limit, t.actions)
        bounds = [stay] if stay is not None else []
    if not bounds:
        raise ConfigError(
            "nothing ends an episode in this config (no epsilon floor, no stay rule): set "
            "task.max_steps, agent.epsilon_min > 0 or task.stay_limit"
        )
    return min(bounds)


def check_run_size(config, joint: str, strides: int, workbooks: bool) -> None:
    """Refuse a run whose records or workbooks could exceed the documented limits."""
    if strides > MAX_STRIDES:
        raise ConfigError(f"--strides {strides} is over the limit of {MAX_STRIDES}")
    states = config.joints[joint].states
    cap = episode_step_cap(config, states)
    rows = strides * (cap + 1) + strides * states  # step rows (+ the goal move) and Q snapshots
    if rows > config.run.max_records:
        raise ConfigError(
            f"{strides} strides of {joint} could record {rows:,} rows (up to {cap} moves an "
            f"episode), over run.max_records = {config.run.max_records:,}; lower --strides or "
            "task.max_steps, or raise run.max_records"
        )
    if workbooks and strides > MAX_SHEETS:
        raise ConfigError(
            f"{strides} strides would write {strides} sheets per workbook, over the {MAX_SHEETS} "
            "a spreadsheet program opens; lower --strides or write no workbooks"
        )
    if workbooks and cap + 2 > EXCEL_ROWS:
        raise ConfigError(
            f"an episode of up to {cap} moves would not fit one sheet ({EXCEL_ROWS} rows); "
            "lower task.max_steps"
        )
