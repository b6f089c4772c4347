"""Loading the configuration: defaults < a YAML file < command-line values, in one function.

``resolve`` is the only way a ``Config`` is made from outside data. Unknown keys, wrong types
and out-of-range values are one-line ``ConfigError``s, raised before any work starts.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from pathlib import Path
from typing import Any

import yaml

from biped_cli.config.limits import MAX_STATES, episode_step_cap
from biped_cli.config.names import MAX_SEED, name_problems
from biped_cli.config.schema import (
    AGENT_VARIANTS,
    BACKENDS,
    LEGS,
    Config,
    JointConfig,
    final_goal,
)
from biped_cli.errors import ConfigError


def _coerce(value: Any, tp: Any, where: str) -> Any:
    """Check ``value`` against the annotation ``tp`` and convert lists to tuples."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _coerce(value, inner[0], where)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where} must be a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(v, args[0], f"{where}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{where} must have {len(args)} items, got {len(value)}")
        return tuple(_coerce(v, a, f"{where}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where} must be a whole number, got {value!r}")
        if abs(value) > 2**63 - 1:
            raise ConfigError(f"{where} is out of range, got {value}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{where} must be a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be text, got {value!r}")
        return value
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, None, where)
    raise ConfigError(f"{where}: unsupported setting type {tp!r}")


def _build(cls: type, data: Any, base: Any, where: str) -> Any:
    """Build dataclass ``cls`` from ``data`` layered over ``base`` (or the defaults)."""
    if data is None:  # an empty section in YAML
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{where or 'the config'} must be a mapping of keys to values")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ConfigError(
            f"unknown key {(where + '.') if where else ''}{unknown[0]} "
            f"(known: {', '.join(sorted(names))})"
        )
    base = base if base is not None else cls()
    values = {}
    for f in dataclasses.fields(cls):
        key = f"{where}.{f.name}" if where else f.name
        if f.name not in data:
            continue
        current = getattr(base, f.name)
        if f.name == "joints" and cls is Config:
            values[f.name] = _build_joints(data[f.name], current, key)
        elif dataclasses.is_dataclass(hints[f.name]):
            values[f.name] = _build(hints[f.name], data[f.name], current, key)
        else:
            values[f.name] = _coerce(data[f.name], hints[f.name], key)
    return dataclasses.replace(base, **values)


def _build_joints(data: Any, base: dict[str, JointConfig], where: str) -> dict[str, JointConfig]:
    """Joints are data: a file may override known joints or add new ones."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where} must map joint names to their grids")
    joints = dict(base)
    for name, spec in data.items():
        joints[str(name)] = _build(JointConfig, spec, base.get(name), f"{where}.{name}")
    return joints




# size: one flat check per setting; splitting would only scatter the list
def validate(cfg: Config) -> Config:
    """Raise ``ConfigError`` naming the first out-of-range value."""
    problems: list[str] = []
    a, t, r = cfg.agent, cfg.task, cfg.run
    if not 0 < a.alpha <= 1:
        problems.append(f"agent.alpha must be in (0, 1], got {a.alpha}")
    if not 0 <= a.gamma < 1:
        problems.append(f"agent.gamma must be in [0, 1), got {a.gamma}")
    if not 0 <= a.epsilon <= 1:
        problems.append(f"agent.epsilon must be in [0, 1], got {a.epsilon}")
    if not 0 < a.epsilon_decay <= 1:
        problems.append(f"agent.epsilon_decay must be in (0, 1], got {a.epsilon_decay}")
    if not 0 <= a.epsilon_min < 1:
        problems.append(f"agent.epsilon_min must be in [0, 1), got {a.epsilon_min}")
    if not 0 <= a.random_low < a.random_high <= 1:
        problems.append(
            f"agent.random_low/random_high must satisfy 0 <= low < high <= 1, "
            f"got {a.random_low}, {a.random_high}"
        )
    if not 0 <= a.value_decay <= 1:
        problems.append(f"agent.value_decay must be in [0, 1], got {a.value_decay}")
    if a.variant not in AGENT_VARIANTS:
        problems.append(
            f"agent.variant must be one of {', '.join(AGENT_VARIANTS)}, got {a.variant!r}"
        )
    if r.backend not in BACKENDS:
        problems.append(f"run.backend must be one of {', '.join(BACKENDS)}, got {r.backend!r}")
    if r.leg not in LEGS:
        problems.append(f"run.leg must be left or right, got {r.leg!r}")
    if not 0 <= r.seed <= MAX_SEED:
        problems.append(f"run.seed must be in 0..{MAX_SEED}, got {r.seed}")
    if r.max_records < 1:
        problems.append(f"run.max_records must be >= 1, got {r.max_records}")
    if t.max_steps is not None and t.max_steps < 1:
        problems.append(f"task.max_steps must be >= 1 or null, got {t.max_steps}")
    problems += name_problems("run.scenario", r.scenario)
    if not t.actions or len(set(t.actions)) != len(t.actions) or min(t.actions) < 0:
        problems.append(f"task.actions must be distinct non-negative steps, got {list(t.actions)}")
    elif max(t.actions) == 0:
        problems.append("task.actions needs at least one forward step (a positive value)")
    if t.stay_limit is not None and t.stay_limit < 1:
        problems.append(f"task.stay_limit must be >= 1 or null, got {t.stay_limit}")
    if t.reward_rate is not None and t.reward_rate <= 0:
        problems.append(f"task.reward_rate must be > 0 or null, got {t.reward_rate}")
    if t.goal_shift is not None:
        ep, g = t.goal_shift
        if ep < 1:
            problems.append(f"task.goal_shift episode must be >= 1, got {ep}")
        for name, j in cfg.joints.items():
            if not 2 <= g <= j.states:
                problems.append(f"task.goal_shift goal must be in 2..{j.states} for joint {name}")
    if not cfg.joints:
        problems.append("joints must name at least one joint")
    for name, j in cfg.joints.items():
        problems += name_problems(f"joint name {name!r}", name)
        if not 2 <= j.states <= MAX_STATES:
            problems.append(f"joints.{name}.states must be in 2..{MAX_STATES}, got {j.states}")
        if j.start_deg == j.goal_deg:
            problems.append(f"joints.{name}: start_deg and goal_deg must differ")
        if t.goal is not None and not 2 <= t.goal <= j.states:
            problems.append(f"task.goal must be in 2..{j.states} for joint {name}, got {t.goal}")
            continue
        lo, hi = t.execution_start
        final = final_goal(t, j.states)
        if not 1 <= lo <= hi <= final - 1:
            problems.append(
                f"task.execution_start must satisfy 1 <= low <= high <= {final - 1} "
                f"(below the goal state {final} of joint {name}), got [{lo}, {hi}]"
            )
    problems += cfg.physics.validate() + cfg.vision.validate() + cfg.walk.validate()
    problems += cfg.free.validate()
    if problems:
        raise ConfigError(problems[0])
    for j in cfg.joints.values():
        episode_step_cap(cfg, j.states)  # something must end every episode
    return cfg


MAX_CONFIG_BYTES, MAX_YAML_DEPTH = 1_000_000, 20


class _YamlRefused(yaml.MarkedYAMLError):
    """A YAML construct a config may not use (a duplicate key, deep nesting)."""


class _StrictLoader(yaml.SafeLoader):
    """YAML's safe loader that refuses duplicate keys and nesting deeper than a config needs."""

    def compose_node(self, parent, index):
        self._depth = getattr(self, "_depth", 0) + 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                mark = self.peek_event().start_mark
                raise _YamlRefused(None, None, f"nested over {MAX_YAML_DEPTH} levels", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise _YamlRefused(None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


def read_yaml(path: Path) -> dict:
    """Read one config file; every failure is a one-line ``ConfigError``."""
    path = Path(path)
    if path.exists() and not path.is_file():
        raise ConfigError(f"config file {path} is not a regular file; pass a YAML file")
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist (see configs/ for examples)")
    if path.stat().st_size > MAX_CONFIG_BYTES:
        raise ConfigError(f"config file {path} is over {MAX_CONFIG_BYTES // 1000} kB")
    try:
        data = yaml.load(path.read_text(encoding="utf-8"), Loader=_StrictLoader)  # noqa: S506
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        line = getattr(getattr(exc, "problem_mark", None), "line", None)
        at = f" near line {line + 1}" if line is not None else ""
        why = f": {exc.problem}" if isinstance(exc, _YamlRefused) else ""
        raise ConfigError(f"config file {path} is not valid YAML{at}{why}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path} must hold a mapping of sections (run:, agent:, ...)")
    return data


def resolve(path: Path | None = None, overrides: dict[str, dict[str, Any]] | None = None) -> Config:
    """Defaults < file < overrides (``{"run": {"seed": 3}}``), validated, in one place."""
    cfg = Config()
    if path is not None:
        cfg = _build(Config, read_yaml(path), cfg, "")
    if overrides:
        clean = {
            sec: {k: v for k, v in vals.items() if v is not None} for sec, vals in overrides.items()
        }
        cfg = _build(Config, {s: v for s, v in clean.items() if v}, cfg, "")
    return validate(cfg)
