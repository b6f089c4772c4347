"""The configuration's schema: frozen dataclasses whose defaults are the thesis configuration.

Every field carries help text and the thesis section its default comes from. Files and
overrides are merged and validated in ``config.load``; ``config.dump`` writes the schema as
commented YAML (``configs/thesis.yaml``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from typing import Any

from biped_cli.config.freewalk import FreeWalkConfig
from biped_cli.config.physics import PhysicsConfig
from biped_cli.config.vision import VisionConfig
from biped_cli.config.walk import WalkConfig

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
    max_records: int = _f(
        5_000_000,
        "most record rows (steps and Q snapshots) a run may hold; a run that could exceed it is "
        "refused before it starts",
        "our choice: about 1 GB of memory (README Bad input)",
    )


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
    max_steps: int | None = _f(
        None,
        "most moves of one learning episode (null: the epsilon floor or the stay rule bounds it)",
        "our choice; the thesis's bound is its epsilon floor (App. D: epsilon < 1e-5)",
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
    walk: WalkConfig = field(default_factory=WalkConfig)
    free: FreeWalkConfig = field(default_factory=FreeWalkConfig)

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


def goal_at(task: TaskConfig, episode: int, n_states: int) -> int:
    """The 1-based goal state of learning episode ``episode`` (``task.goal``, ``goal_shift``)."""
    if task.goal_shift is not None and episode >= task.goal_shift[0]:
        return task.goal_shift[1]
    return n_states if task.goal is None else task.goal


def final_goal(task: TaskConfig, n_states: int) -> int:
    """The 1-based goal a run ends with: what its stored table leads to in execution."""
    return task.goal_shift[1] if task.goal_shift is not None else goal_at(task, 1, n_states)
