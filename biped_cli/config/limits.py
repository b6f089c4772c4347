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
#: the walk's simulated time: one gait period, the walking cap, each other phase (stand, stop,
#: settle, the kick's roll); what they add up to is simulated (and rendered) tick by tick
MAX_PERIOD_S, MAX_WALK_S, MAX_PHASE_S = 10.0, 300.0, 30.0
#: a rendered camera frame's side (px): PyBullet's renderer holds ~12 bytes a pixel
MAX_IMAGE_PX = 4096
#: walk.gif: frames per simulated second, a panel's side, and the frames' memory (bytes)
MAX_GIF_FPS, MAX_GIF_PX, MAX_FILM_BYTES = 30.0, 1280, 500_000_000
MAX_SWEEP_TASKS = 100_000  # tasks one sweep may plan (planning holds them all in memory)
MAX_BALL_M = 100.0  # a --ball farther than this (m) from the robot is unreachable outright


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


def walk_seconds(walk) -> float:
    """The most simulated seconds of one walk under the walk settings ``walk``."""
    kick = walk.kick_roll_max_s if walk.kick else 0.0
    return walk.stand_s + walk.max_walk_s + walk.stop_s + walk.settle_max_s + kick


def film_bytes(walk) -> int:
    """Memory walk.gif's frames could take: each frame's side view, camera view (RGB) and
    its two-panel quantized frame, at ``gif_fps`` over the longest walk."""
    w, h = walk.gif_size_px
    frames = math.ceil(walk.gif_fps * walk_seconds(walk)) + 1 if walk.gif_fps > 0 else 0
    return frames * w * h * (3 + 3 + 2)


def film_problems(walk) -> list[str]:
    """The GIF's size x rate x walk length over MAX_FILM_BYTES, as a message (else none)."""
    need = film_bytes(walk)
    if need <= MAX_FILM_BYTES:
        return []
    return [f"walk.gif_fps {walk.gif_fps:g} x walk.gif_size_px {list(walk.gif_size_px)} over "
            f"a walk of up to {walk_seconds(walk):g} s could hold {need / 1e6:,.0f} MB of GIF "
            f"frames, over the limit of {MAX_FILM_BYTES / 1e6:,.0f} MB; lower walk.gif_fps "
            "(0: no GIF), walk.gif_size_px or walk.max_walk_s"]


def check_walk_size(config) -> None:
    """Refuse a walk whose segment tables could record more than ``run.max_records`` rows:
    each segment of a joint's grid learns ``walk.table_strides`` episodes, on at most the
    joint's states (the learn path's bound, ``check_run_size``, per segment)."""
    strides = config.walk.table_strides
    for joint, j in config.joints.items():
        cap = episode_step_cap(config, j.states)
        rows = strides * (cap + 1) + strides * j.states
        if rows > config.run.max_records:
            raise ConfigError(
                f"walk.table_strides = {strides} could record {rows:,} rows per {joint} "
                f"segment table (up to {cap} moves an episode), over run.max_records = "
                f"{config.run.max_records:,}; lower walk.table_strides or task.max_steps, or "
                "raise run.max_records"
            )


def check_sweep_size(tasks: int, what: str) -> None:
    """Refuse, before planning, a sweep of more than MAX_SWEEP_TASKS tasks."""
    if tasks > MAX_SWEEP_TASKS:
        raise ConfigError(f"{what} would plan {tasks:,} tasks, over the limit of "
                          f"{MAX_SWEEP_TASKS:,}; lower --seeds or --forgetting-seeds")
