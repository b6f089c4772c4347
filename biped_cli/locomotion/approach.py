"""The approach to the ball on the physics robot (issue 17): the free walk, handed over near
the ball to a policy that chooses each step's length, or to stop, at every touchdown.

``ApproachWorld`` walks the free walker by its normal plan (look, search, walk with its
re-localization at every touchdown) to the first touchdown where the robot estimates the stop
aim at most ``task.start_m`` ahead, and keeps that moment: the physics state (PyBullet's
snapshot) and a copy of everything the mission and its controller hold. Every approach
(a learning episode, or the walk's own end) starts from that moment, so an episode costs a few
steps of physics, not a whole walk. The controller sees only sensor readings throughout; the
reward is computed from the simulator's truth after the episode.

``ApproachPolicy`` is what the mission consults at each touchdown (``FreeMission.policy``):
it bins the robot's own estimate of the remaining distance, asks its chooser for an action,
and sets the next step's length (the footstep planner's longest step) toward a target beyond
the ball, or stops (the feet close beside the foot that just landed).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from biped_cli.config import Config
from biped_cli.learning.approach import ApproachTask
from biped_cli.locomotion import footsteps as fs
from biped_cli.locomotion import freemission as fm
from biped_cli.locomotion.freeeyes import FreeEyes
from biped_cli.locomotion.protocol import Outcome
from biped_cli.locomotion.records import FreeWalkResult
from biped_cli.sim.freeworld import FreeWorld

BEYOND_M = 1.0  # while the policy walks, the planner aims this far past the ball
Chooser = Callable[[int, float], int]  # (state, remaining m) -> action index


@dataclass
class Decision:
    """One touchdown's decision: the state, the remaining distance (m), the action, when."""

    state: int
    remaining_m: float
    action: int
    t_s: float
    wall_s: float


@dataclass
class ApproachPolicy:
    """Consulted at every touchdown of the walk; ``choose`` None only hands over (it halts
    the loop at the first touchdown within ``task.start_m`` of the aim)."""

    task: ApproachTask
    choose: Chooser | None
    decisions: list[Decision] = field(default_factory=list)
    stopped: bool = False
    ended: str | None = None  # why the policy ended the episode early: "pushed", "timeout"
    stop_pose: tuple | None = None  # where the stop put the walking frame

    def remaining_m(self, m: fm.FreeMission) -> float:
        """The robot's estimate of how far a stop here would leave its toes from the aim:
        from the frame beside the foot that just landed to the stop pose short of the ball."""
        frame = fs.frame_of(m.est.feet[m.ctl.support], m.fc.stance_width_m)
        return float(np.hypot(*(m.ball_est - np.array(frame[:2])))) - m.reach_m

    def touchdown(self, m: fm.FreeMission) -> bool:
        """Decide at this touchdown; True ends the mission's loop here."""
        if self.stopped:
            self.hold(m)
            return False
        if m.ball_est is None:
            return False
        remaining = self.remaining_m(m)
        if self.choose is None:
            return remaining <= self.task.start_m
        if self.over(m):
            return True
        self.decide(m, self.choose(self.task.state(remaining), remaining), remaining)
        return False

    def hold(self, m: fm.FreeMission) -> None:
        """The look at this touchdown re-aimed the walk: the stop stands."""
        m.ctl.target = self.stop_pose
        m.ctl._replan(first=False)

    def over(self, m: fm.FreeMission) -> bool:
        """Whether the approach has ended without a stop: the ball touched, or out of
        decisions (``ended`` says which)."""
        if m.touched:
            self.ended = "pushed"
        elif len(self.decisions) >= self.task.max_decisions:
            self.ended = "timeout"
        return self.ended is not None

    def decide(self, m: fm.FreeMission, action: int, remaining_m: float,
               length_m: float | None = None) -> None:
        """Take ``action`` here (a step of ``length_m`` instead of the action's, if given)."""
        self.decisions.append(Decision(self.task.state(remaining_m), remaining_m, action,
                                       m.world.sim_time_s, time.perf_counter()))
        apply_action(m, self.task, action, length_m)
        self.stopped = action == self.task.stop
        self.stop_pose = m.ctl.target


def apply_action(m: fm.FreeMission, task: ApproachTask, action: int,
                 length_m: float | None = None) -> None:
    """Re-plan the steps from this touchdown: stop beside the stance foot, or walk on toward
    a point past the ball with the chosen step length as the longest step."""
    ctl = m.ctl
    stance = m.est.feet[ctl.support]
    if action == task.stop:
        ctl.set_target(fs.frame_of(stance, m.fc.stance_width_m))
    else:
        step = task.step_m(action) if length_m is None else float(length_m)
        ctl.lim = dataclasses.replace(ctl.lim, max_step_m=step)
        frame = np.array(fs.frame_of(stance, m.fc.stance_width_m)[:2])
        d = m.ball_est - frame
        u = d / max(float(np.hypot(*d)), 1e-9)
        far = m.ball_est + BEYOND_M * u
        ctl.set_target((float(far[0]), float(far[1]), math.atan2(u[1], u[0])))
    # the touchdown's plan was made a moment ago, in this same control period, from the old
    # limits: made again now, the swing that starts next follows the decision
    ctl._replan(first=False)


@dataclass(frozen=True)
class Episode:
    """What one approach did: its decisions, how it ended, and the walk's result."""

    decisions: list[Decision]
    ended: str  # stopped | fell | pushed | timeout | lost
    result: FreeWalkResult

    @property
    def gap_m(self) -> float:
        """The true stop gap (toe to ball surface, m)."""
        return self.result.stop_gap_m


class ApproachWorld:
    """One scenario's physics: the world, the walk to the hand-over, and its snapshot."""

    def __init__(self, config: Config, ball_xy, reference_bgr: np.ndarray | None,
                 task: ApproachTask) -> None:
        self.cfg, self.task, self.t0 = config, task, time.perf_counter()
        self.world = FreeWorld(config.physics, fm.motors(config), "biped12",
                               config.free.spinning_friction)
        w = self.world
        w.add_ball(float(ball_xy[0]), float(ball_xy[1]), config.vision.ball_radius_m,
                   config.walk.ball_mass_kg)
        self.eyes = None if reference_bgr is None else FreeEyes(config, w, reference_bgr)
        self.ball0, self.torso0 = w.ball_position(), w.base_state()[0]
        m = fm.FreeMission(config, w, self.eyes, config.run.seed)
        m.policy = ApproachPolicy(task, None)
        m.run(None, config.run.seed)
        self.prefix = m
        self.handed_over = m.halt
        self.handle = w.save() if m.halt else None
        self.n_looks = 0 if self.eyes is None else len(self.eyes.looks)
        self.prefix_wall_s = time.perf_counter() - self.t0

    def __enter__(self) -> ApproachWorld:
        return self

    def __exit__(self, *exc) -> None:
        if self.eyes is not None:
            self.eyes.close()
        self.world.close()

    def first_sighting(self) -> tuple[float, float] | None:
        """Where the robot first saw the ball (its own frame, m): the scenario."""
        seen = [k for k in (self.eyes.looks if self.eyes else []) if k.found]
        return None if not seen else seen[0].ball_est_xy_m

    def prefix_result(self) -> FreeWalkResult:
        """The walk's result when it never reached the hand-over (fell, lost, stopped)."""
        return self.score(self.prefix)

    def fork(self, policy: ApproachPolicy, noise: int | None = None, keep: bool = False
             ) -> fm.FreeMission:
        """The mission at the hand-over again, with ``policy``: ``noise`` reseeds the sensors'
        noise (learning episodes each draw their own); ``keep`` keeps the walk's records and
        film whole (a learning episode records no film and starts its ticks afresh)."""
        w = self.world
        w.restore(self.handle)
        if self.eyes is not None:
            del self.eyes.looks[self.n_looks:]
        p = self.prefix
        memo = {id(w): w, id(self.eyes): self.eyes}
        if not keep:
            memo.update({id(p.film): [], id(p.rows): [], id(p.stages): []})
        m = copy.deepcopy(p, memo)
        m.halt, m.policy = False, policy
        if not keep:
            m.next_frame_s = math.inf
        if noise is not None:
            m.senses.rng = np.random.default_rng(np.random.SeedSequence(
                [self.cfg.run.seed, zlib.crc32(b"approach/noise"), noise]))
        return m

    def episode(self, choose: Chooser, noise: int | None = None, keep: bool = False
                ) -> Episode:
        """One approach from the hand-over, ``choose`` deciding at every touchdown."""
        m = self.fork(ApproachPolicy(self.task, choose), noise, keep)
        m.policy.touchdown(m)  # the hand-over touchdown's own decision
        m.run(None, self.cfg.run.seed)
        return Episode(m.policy.decisions, ended(m), self.score(m))

    def score(self, m: fm.FreeMission) -> FreeWalkResult:
        """The walk's result from the world's truth; an approach that ended without a stop
        (ball touched, out of decisions) is never reached."""
        result = fm._score(self.cfg, self.world, m, self.ball0, self.torso0, m.touched, self.t0)
        if m.policy is not None and m.policy.ended and result.outcome is Outcome.REACHED:
            result = dataclasses.replace(result, outcome=Outcome.MISSED,
                                         reason=f"the approach ended: {m.policy.ended}")
        return result


def ended(m: fm.FreeMission) -> str:
    """How an approach ended: stopped, fell, pushed, timeout or lost."""
    pol = m.policy
    return (pol.ended if pol is not None and pol.ended else "fell" if m.fall else
            "lost" if m.lost else "timeout" if m.timed_out else "stopped")
