"""Configuration: YAML files become one frozen, validated ``Config``, parsed once.

Defaults (this module, the "embedded" thesis configuration) < a YAML file < command-line
values, merged in ``resolve``. Unknown keys and out-of-range values are ``ConfigError``s.
Every field carries help text and the thesis section its default comes from; ``dump_yaml``
writes them as comments, which is how ``configs/thesis.yaml`` is produced.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from biped_cli.config.physics import PhysicsConfig
from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError

AGENT_VARIANTS = ("thesis", "standard", "value-decay")
BACKENDS = ("grid", "pybullet")
LEGS = ("left", "right")


def _f(default: Any, help: str, source: str = "our choice", **kw) -> Any:
    """A dataclass field with help text and the thesis section its default comes from."""
    return field(default=default, metadata={"help": help, "source": source}, **kw)


@dataclass(frozen=True)
class RunConfig:
    """What a run is about: backend, scenario, leg and the one seed driving every draw."""

    seed: int = _f(0, "seed of every random draw in a run (SeedSequence root)")
    backend: str = _f("pybullet", "environment backend: pybullet (URDF biped physics) or grid "
                      "(the exact replica of the thesis code)", "design card; README Physics")
    scenario: str = _f("default", "lookup-store scenario key (the ball position, thesis 9.3.1)")
    leg: str = _f("left", "leg whose joints learn first (thesis 9.3: left, then right)")


@dataclass(frozen=True)
class AgentConfig:
    """Tabular Q-learning with the thesis's epsilon-decay 'forgetting mechanism'."""

    variant: str = _f(
        "thesis",
        "thesis (faithful), standard (constant epsilon, random ties) or value-decay",
        "digest §4; README Does forgetting help? for the others",
    )
    alpha: float = _f(
        0.99,
        "learning rate (the code's value; the text also says 0.9, 0.5)",
        "App. D QLearn_episodic_*.m, digest §4",
    )
    gamma: float = _f(0.9, "discount factor", "App. D")
    epsilon: float = _f(0.5, "exploration threshold, reset at each episode start", "App. D")
    epsilon_decay: float = _f(0.98, "epsilon multiplier after every counted step", "App. D")
    epsilon_min: float = _f(1e-5, "an episode ends once epsilon falls below this", "App. D")
    random_low: float = _f(0.0, "lower bound of the per-step random number r", "9.1.1 Case II")
    random_high: float = _f(1.0, "upper bound of the per-step random number r", "9.1.1 Case II")
    exploit_last_episode: bool = _f(True, "the last episode always exploits", "App. D")
    value_decay: float = _f(
        0.9,
        "value-decay variant: Q *= this between episodes",
        "Yen & Hickey 2004; README Does forgetting help?",
    )


@dataclass(frozen=True)
class TaskConfig:
    """The finite-state-machine task every joint shares: actions and transition rules."""

    actions: tuple[int, ...] = _f(
        (0, 1), "action values, grid steps per action", "App. D; 9.1.1 Case III drops 0"
    )
    stay_limit: int | None = _f(
        3, "consecutive stays that force one step forward (null: off)", "App. D QLearn_episodic_*.m"
    )
    reward_rate: float | None = _f(
        None,
        "reward = exp(-rate*distance); null reuses agent.alpha",
        "App. D (the code reuses learnRate)",
    )
    goal: int | None = _f(
        None,
        "1-based goal state a run starts with (null: the last grid state, as the thesis)",
        "App. D (the last state); other goals are beyond the thesis",
    )
    goal_shift: tuple[int, int] | None = _f(
        None,
        "dynamic scenario: [episode, 1-based goal state] from that episode on (null: off)",
        "beyond the thesis: its motivation for forgetting (7.8)",
    )
    execution_start: tuple[int, int] = _f(
        (1, 18),
        "execution start index range, 1-based inclusive",
        "App. D QLearn_execution_*.m, 9.3.3",
    )


@dataclass(frozen=True)
class JointConfig:
    """One joint's learning grid: ``linspace(start_deg, goal_deg, states)``."""

    start_deg: float = _f(-45.0, "first grid angle (start state)", "App. D")
    goal_deg: float = _f(45.0, "last grid angle (goal state)", "App. D")
    states: int = _f(21, "number of grid states", "App. D")
    urdf_joint: str = _f("left_hip_pitch", "joint name in the URDF", "thesis 5.1")


def _default_joints() -> dict[str, JointConfig]:
    return {
        "hip": JointConfig(-45.0, 45.0, 21, "hip_pitch"),
        "knee": JointConfig(0.0, 90.0, 21, "knee_pitch"),
        "ankle": JointConfig(-30.0, 30.0, 21, "ankle_pitch"),
    }


@dataclass(frozen=True)
class Config:
    """The whole resolved configuration of a run."""

    run: RunConfig = field(default_factory=RunConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    joints: dict[str, JointConfig] = field(
        default_factory=_default_joints,
        metadata={
            "help": "learning grid per joint; urdf_joint is prefixed with the leg",
            "source": "App. D, digest §2",
        },
    )
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    vision: VisionConfig = field(default_factory=VisionConfig)

    @property
    def reward_rate(self) -> float:
        """The reward's exponent rate: ``task.reward_rate`` or, as in the code, alpha."""
        return self.agent.alpha if self.task.reward_rate is None else self.task.reward_rate

    def urdf_joint(self, joint: str, leg: str | None = None) -> str:
        """URDF name of ``joint`` on ``leg`` (default: the run's leg), e.g. left_hip_pitch."""
        return f"{leg or self.run.leg}_{self.joints[joint].urdf_joint}"

    def fingerprint(self, joint: str) -> str:
        """Hash of everything that shapes what ``joint`` learns (not seed, not scenario).

        Options left unset (None) are left out, so adding an option that is off by default
        keeps the fingerprints of existing configurations, and with them their stored lookup
        tables and run folders.
        """
        learn = {
            "backend": self.run.backend,
            "agent": to_dict(self.agent),
            "task": to_dict(self.task),
            "joint": to_dict(self.joints[joint]),
        }
        if self.run.backend == "pybullet":
            learn["physics"] = to_dict(self.physics)
        blob = json.dumps(_without_unset(learn), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


# ---------------------------------------------------------------------------------------
# building dataclasses from plain data


def _without_unset(data: dict) -> dict:
    """``data`` (nested dicts) without the keys whose value is None."""
    return {
        k: _without_unset(v) if isinstance(v, dict) else v
        for k, v in data.items()
        if v is not None
    }


def to_dict(obj: Any) -> Any:
    """A dataclass (tree) as plain YAML/JSON-able data; tuples become lists."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {k: to_dict(v) for k, v in obj.items()}
    if isinstance(obj, (tuple, list)):
        return [to_dict(v) for v in obj]
    return obj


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
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} must be a number, got {value!r}")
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


def goal_at(task: TaskConfig, episode: int, n_states: int) -> int:
    """The 1-based goal state of learning episode ``episode`` (``task.goal``, ``goal_shift``)."""
    if task.goal_shift is not None and episode >= task.goal_shift[0]:
        return task.goal_shift[1]
    return n_states if task.goal is None else task.goal


def final_goal(task: TaskConfig, n_states: int) -> int:
    """The 1-based goal a run ends with: what its stored table leads to in execution."""
    return task.goal_shift[1] if task.goal_shift is not None else goal_at(task, 1, n_states)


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
    if r.seed < 0:
        problems.append(f"run.seed must be >= 0, got {r.seed}")
    if not r.scenario or "/" in r.scenario:
        problems.append(f"run.scenario must be a non-empty name without '/', got {r.scenario!r}")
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
        if j.states < 2:
            problems.append(f"joints.{name}.states must be >= 2, got {j.states}")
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
    problems += cfg.physics.validate() + cfg.vision.validate()
    if problems:
        raise ConfigError(problems[0])
    return cfg


# ---------------------------------------------------------------------------------------
# files and overrides


def read_yaml(path: Path) -> dict:
    """Read one config file; every failure is a one-line ``ConfigError``."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist (see configs/ for examples)")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        line = getattr(getattr(exc, "problem_mark", None), "line", None)
        at = f" near line {line + 1}" if line is not None else ""
        raise ConfigError(f"config file {path} is not valid YAML{at}") from None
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


def dump_yaml(cfg: Config) -> str:
    """The config as commented YAML: help text and thesis source beside every value."""
    lines = ["# biped configuration. Every value: what it is; [where the default comes from]."]

    def emit(obj: Any, indent: int) -> None:
        pad = "  " * indent
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            note = f.metadata.get("help", "")
            src = f.metadata.get("source")
            comment = f"  # {note} [{src}]" if src else (f"  # {note}" if note else "")
            if dataclasses.is_dataclass(value):
                empty = " {}" if not dataclasses.fields(value) else ""
                lines.append(f"{pad}{f.name}:{empty}{comment}")
                emit(value, indent + 1)
            elif isinstance(value, dict):
                lines.append(f"{pad}{f.name}:{comment}")
                for name, sub in value.items():
                    flow = yaml.safe_dump(to_dict(sub), default_flow_style=True, width=1000)
                    lines.append(f"{pad}  {name}: {flow.strip()}")
            else:
                text = yaml.safe_dump(to_dict(value), default_flow_style=True, width=1000)
                text = text.strip().removesuffix("...").strip()
                lines.append(f"{pad}{f.name}: {text}{comment}")

    emit(cfg, 0)
    return "\n".join(lines) + "\n"
