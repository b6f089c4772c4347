"""Footsteps toward a target pose, and the timeline they make: the ZMP reference the preview
controller tracks and the swing foot's path.

The planner walks a "walking frame" (the point midway between the feet, and its heading) from
where the robot is toward a target pose (x, y, heading): each step turns the frame by at most
``max_turn_rad`` toward the target (toward its heading once near), advances it by at most
``max_step_m`` (and sideways by at most ``max_side_m``), and puts the swing foot half the
stance width beside the frame. Near the target the last step closes the feet side by side.
Pure numbers: a pose is (x, y, yaw) of an ankle point on the ground plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.sim.model import OTHER

TOL_M, TOL_RAD = 0.03, 0.06  # a pose within these of the target has reached it
SIDE_SIGN = {"left": 1.0, "right": -1.0}


@dataclass(frozen=True)
class Footstep:
    """Where a foot lands: its side, its ankle point (x, y, m) and heading (rad)."""

    side: str
    x: float
    y: float
    yaw: float

    @property
    def xy(self) -> np.ndarray:
        """The ankle point on the ground (m)."""
        return np.array([self.x, self.y])


@dataclass(frozen=True)
class StepLimits:
    """How far one step may go: forward, backward, sideways (m), and its turn (rad)."""

    max_step_m: float
    max_back_m: float
    max_side_m: float
    max_turn_rad: float
    width_m: float  # ankle-to-ankle distance across the stance


def wrap(angle: float) -> float:
    """An angle wrapped into (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def frame_of(stance: Footstep, width_m: float) -> tuple[float, float, float]:
    """The walking frame (x, y, yaw) a stance foot stands beside."""
    s = SIDE_SIGN[stance.side] * width_m / 2
    return stance.x + s * math.sin(stance.yaw), stance.y - s * math.cos(stance.yaw), stance.yaw


def foot_at(frame: tuple[float, float, float], side: str, width_m: float) -> Footstep:
    """The foot of ``side`` beside a walking frame."""
    x, y, yaw = frame
    s = SIDE_SIGN[side] * width_m / 2
    return Footstep(side, x - s * math.sin(yaw), y + s * math.cos(yaw), yaw)


def next_frame(frame, target, lim: StepLimits, near_m: float) -> tuple[float, float, float]:
    """The walking frame after one step toward ``target`` (x, y, yaw)."""
    x, y, yaw = frame
    dx, dy = target[0] - x, target[1] - y
    dist = math.hypot(dx, dy)
    want = target[2] if dist < near_m else math.atan2(dy, dx)
    turn = float(np.clip(wrap(want - yaw), -lim.max_turn_rad, lim.max_turn_rad))
    yaw2 = yaw + turn
    c, s = math.cos(yaw2), math.sin(yaw2)
    fwd, side = c * dx + s * dy, -s * dx + c * dy
    # turning hard: shorter steps, so the feet do not cross
    scale = 1.0 - 0.5 * abs(turn) / lim.max_turn_rad if lim.max_turn_rad > 0 else 1.0
    fwd = float(np.clip(fwd, -lim.max_back_m, lim.max_step_m * scale))
    side = float(np.clip(side, -lim.max_side_m, lim.max_side_m))
    return x + c * fwd - s * side, y + s * fwd + c * side, yaw2


def plan(stance: Footstep, target, lim: StepLimits, n_steps: int,
         other: Footstep | None = None, tol_m: float = TOL_M, tol_rad: float = TOL_RAD
         ) -> list[Footstep]:
    """Up to ``n_steps`` landings after ``stance`` toward the target pose; the list ends with
    the feet side by side at the target once it is reached (a closing step of the last
    stance foot only where it does not already stand beside the last landing, within the
    tolerances), and is empty when they already are (``other``: where the other foot is)."""
    steps, frame = [], frame_of(stance, lim.width_m)
    side, near = OTHER[stance.side], 2.0 * lim.max_step_m
    if other is not None and _at(frame, target, tol_m, tol_rad) and closes(
            stance, other, lim.width_m, tol_m, tol_rad):
        return []
    for _ in range(n_steps):
        nf = next_frame(frame, target, lim, near)
        steps.append(foot_at(nf, side, lim.width_m))
        done = _at(nf, target, tol_m, tol_rad)
        moved = (math.hypot(nf[0] - frame[0], nf[1] - frame[1]) > 1e-4
                 or abs(nf[2] - frame[2]) > 1e-4)
        frame, side = nf, OTHER[side]
        if done or not moved:
            last_other = steps[-2] if len(steps) >= 2 else stance
            if not closes(steps[-1], last_other, lim.width_m, tol_m, tol_rad):
                steps.append(foot_at(frame, side, lim.width_m))  # close: feet side by side
            break
    return steps


def keep_apart(stance: Footstep, land: Footstep, min_width_m: float) -> Footstep:
    """``land`` moved sideways, if need be, to stay ``min_width_m`` beside ``stance`` on its
    own side (the feet never cross)."""
    c, s = math.cos(stance.yaw), math.sin(stance.yaw)
    dx, dy = land.x - stance.x, land.y - stance.y
    fwd, side = c * dx + s * dy, -s * dx + c * dy
    side = SIDE_SIGN[land.side] * max(SIDE_SIGN[land.side] * side, min_width_m)
    return Footstep(land.side, stance.x + c * fwd - s * side, stance.y + s * fwd + c * side,
                    land.yaw)


def closes(before: Footstep, last: Footstep, width_m: float, tol_m: float = TOL_M,
           tol_rad: float = TOL_RAD) -> bool:
    """Whether ``last`` stands beside ``before``, feet side by side within the planner's
    tolerances (the end of a plan: nothing swings after it)."""
    beside = foot_at(frame_of(before, width_m), last.side, width_m)
    return (last.side != before.side and math.hypot(beside.x - last.x, beside.y - last.y)
            < tol_m and abs(wrap(beside.yaw - last.yaw)) < tol_rad)


def stand_point(a: Footstep, b: Footstep, ahead_m: float) -> np.ndarray:
    """Where the ZMP rests with the feet side by side at ``a`` and ``b``: their midpoint,
    ``ahead_m`` forward (the soles' centre is ahead of the ankles)."""
    yaw = math.atan2(math.sin(a.yaw) + math.sin(b.yaw), math.cos(a.yaw) + math.cos(b.yaw))
    return 0.5 * (a.xy + b.xy) + ahead_m * np.array([math.cos(yaw), math.sin(yaw)])


def ends(supports: list[Footstep], width_m: float, ahead_m: float
         ) -> tuple[list[Footstep], np.ndarray | None]:
    """The supports the ZMP stands on in turn, and where it rests after the last (None: on
    the last). A plan that ends with the feet side by side rests the ZMP between them after
    the closing step's double support, as the plan made at that touchdown will: the closing
    foot gets no single support of its own (were it given one, the two plans would disagree
    and the pattern would swing the CoM toward the closing foot and back)."""
    if len(supports) >= 2:
        end = stand_point(supports[-2], supports[-1], ahead_m)
        # asked as the planner and the touchdown's plan ask it (the last landing beside the
        # foot before it): asked the other way round, a foot 3 cm ahead in a turn closed for
        # one and not the other, and the CoM swung toward the closing foot and back (a fall)
        if closes(supports[-1], supports[-2], width_m):
            return supports[:-1], end
        return supports, end
    return supports, None


def _at(frame, target, tol_m: float, tol_rad: float) -> bool:
    return (math.hypot(target[0] - frame[0], target[1] - frame[1]) < tol_m
            and abs(wrap(target[2] - frame[2])) < tol_rad)


@dataclass(frozen=True)
class StepTiming:
    """How long a step takes: double support, then single support (s)."""

    double_s: float
    single_s: float

    @property
    def step_s(self) -> float:
        """One whole step (s)."""
        return self.double_s + self.single_s


def sole_point(step: Footstep, ahead_m: float) -> np.ndarray:
    """The ZMP target under a foot: ``ahead_m`` in front of its ankle point (m)."""
    return step.xy + ahead_m * np.array([math.cos(step.yaw), math.sin(step.yaw)])


def zmp_reference(start_xy: np.ndarray, supports: list[Footstep], timing: StepTiming,
                  dt_s: float, horizon_s: float, ahead_m: float, end_xy: np.ndarray | None,
                  first_double_s: float | None = None) -> np.ndarray:
    """(N, 2) ZMP reference from now: from ``start_xy``, over each step a double-support
    shift onto its support foot (the first one ``first_double_s`` long, if given) then single
    support on it; after the last, a shift to ``end_xy`` (the feet's midpoint) and staying."""
    n = int(round(horizon_s / dt_s)) + 1
    out = np.empty((n, 2))
    t = np.arange(n) * dt_s
    prev = np.asarray(start_xy, float)
    k0 = 0
    for i, step in enumerate(supports):
        p = sole_point(step, ahead_m)
        ds = first_double_s if i == 0 and first_double_s is not None else timing.double_s
        k1 = min(n, k0 + int(round(ds / dt_s)))
        k2 = min(n, k1 + int(round(timing.single_s / dt_s)))
        if k1 > k0:
            a = ((t[k0:k1] - t[k0]) / ds)[:, None]
            out[k0:k1] = prev + a * (p - prev)
        out[k1:k2] = p
        prev, k0 = p, k2
        if k0 >= n:
            return out
    end = prev if end_xy is None else np.asarray(end_xy, float)
    k1 = min(n, k0 + int(round(timing.double_s / dt_s)))
    if k1 > k0:
        a = ((t[k0:k1] - t[k0]) / timing.double_s)[:, None]
        out[k0:k1] = prev + a * (end - prev)
    out[k1:] = end
    return out


def swing_pose(start: Footstep, land: Footstep, s: float, height_m: float
               ) -> tuple[np.ndarray, float]:
    """The swing ankle point (x, y, z above its ground height, m) and yaw at swing fraction
    ``s`` (0..1): a minimum-jerk sweep, lifted by a smooth bump that lands flat."""
    s = min(1.0, max(0.0, s))
    b = s**3 * (10 - 15 * s + 6 * s * s)
    xy = start.xy + b * (land.xy - start.xy)
    z = height_m * 16.0 * s * s * (1.0 - s) ** 2
    return np.array([xy[0], xy[1], z]), start.yaw + b * wrap(land.yaw - start.yaw)
