"""The walking-controller interface, in the spirit of dm_control's Physics/Task split.

A walk is three parts that talk only through the types here:

* the **world** (``sim.walkworld.WalkWorld``, ``sim.freeworld.FreeWorld``): the physics, the
  simulator's truth, the motors;
* a **controller** (``Controller``): typed sensor readings in, joint ``Targets`` out, once per
  physics step. It never sees the world. The thesis walk's gait/tables controller
  (``locomotion.controller.WalkController``) reads ``sensing.Readings``; the free walker
  (``locomotion.freewalk.FreeWalker``) reads ``freesense.Reading``. A controller says when a
  foot has landed (``landed_now``) and when it has finished what it was asked (``done``);
  where it should go is set by the task (``WalkController.aim``, ``FreeWalker.set_target``);
* a **task** (``locomotion.task.ThesisWalk``, ``locomotion.freemission.FreeMission``): handed
  the world and the controller, it reads the sensors, steps the world, and owns the stop
  decision, the fall test, the looks and the records; the scoring at the end turns the
  world's truth into the result dataclass (``records.WalkResult``, ``records.FreeWalkResult``),
  whose ``outcome`` is an ``Outcome``. run.json is written once from that result
  (``experiments.walk``, ``experiments.freewalk``), and ``Outcome.error`` maps each outcome to
  its exit code, once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Protocol, TypeVar

from biped_cli.errors import (
    BallLostError,
    BipedError,
    MissedError,
    UnreachableError,
    WalkFellError,
)

# a ball that moved more than this (m) before the stop was pushed: the outcome is missed
MOVED_M = 0.01


class Outcome(str, Enum):
    """How a walk ended (run.json ``outcome``); ``error`` is its exit code's error."""

    REACHED = "reached"
    FELL = "fell"
    BALL_LOST = "ball_lost"
    UNREACHABLE = "unreachable"
    MISSED = "missed"

    def __str__(self) -> str:  # the value in f-strings, str() and sheets, on every Python
        return self.value

    def __format__(self, spec: str) -> str:
        return format(self.value, spec)

    @property
    def error(self) -> type[BipedError] | None:
        """The error that ends the command with this outcome's exit code (None: exit 0)."""
        return EXIT_ERRORS[self]


EXIT_ERRORS: dict[Outcome, type[BipedError] | None] = {
    Outcome.REACHED: None, Outcome.FELL: WalkFellError, Outcome.BALL_LOST: BallLostError,
    Outcome.UNREACHABLE: UnreachableError, Outcome.MISSED: MissedError,
}


@dataclass(frozen=True)
class Targets:
    """One control period's joint position targets (rad) by URDF joint name, with a velocity
    feed-forward (rad/s) for some of them; joints not named keep their last targets."""

    angles_rad: Mapping[str, float]
    rates_rad_s: Mapping[str, float] | None = None


R = TypeVar("R", contravariant=True)


class Controller(Protocol[R]):
    """What a task needs of a walking controller: readings in, targets out."""

    stage: str  # what it is doing now, for the records ("stand", "walk", ...)
    landed_now: str | None  # the leg whose touchdown the last command registered, or None

    def command(self, readings: R) -> Targets:
        """The joint targets for this control period, from this instant's readings."""
        ...

    @property
    def done(self) -> bool:
        """True once it stands where it was asked to go."""
        ...
