"""The guided walk's support polygon from the loaded soles' link states, one physics step's
or a whole walk's at once.

A walk records each step's sole states (PyBullet's, as read) and asks for the ZMP margins of
all its steps together when its records are read: the same floats as asking step by step
(numpy's stacked products run one BLAS product per matrix, as one product at a time does),
without numpy's per-call cost on every physics step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: one loaded sole as read: ankle position, rotation (9, row-major), linear and angular
#: velocity (world frame)
SoleState = tuple[Sequence[float], Sequence[float], Sequence[float], Sequence[float]]


@dataclass(frozen=True)
class SoleBox:
    """A sole's rectangle about its ankle (m) and the time step (s) its state is moved back
    by: PyBullet finds the contacts before a step's integration, so each sole is taken back
    along its velocity by one step (a landing foot moves ~5 mm)."""

    toe_m: float
    heel_m: float
    half_width_m: float
    below_m: float
    dt_s: float

    def offsets(self) -> np.ndarray:
        """The four corners about the ankle as (4, 3, 1) column vectors."""
        return np.array([[[dx], [dy], [-self.below_m]] for dx in (self.toe_m, -self.heel_m)
                         for dy in (-self.half_width_m, self.half_width_m)])


def _corners(states: Sequence[SoleState], box: SoleBox) -> np.ndarray:
    """(n, 4, 2) world corners (x, y) of n soles."""
    pos, rot, vel, ang = (np.array(a, dtype=float) for a in zip(*states))
    dt = box.dt_s
    rot = rot.reshape(-1, 3, 3)
    back = -dt * ang  # the rotation over one step, undone (small angle)
    undo = np.zeros_like(rot)
    undo[:, 0, 1], undo[:, 0, 2] = -back[:, 2], back[:, 1]
    undo[:, 1, 0], undo[:, 1, 2] = back[:, 2], -back[:, 0]
    undo[:, 2, 0], undo[:, 2, 1] = -back[:, 1], back[:, 0]
    rot = rot + np.matmul(undo, rot)
    ankle = pos - dt * vel
    return (ankle[:, None, :] + np.matmul(rot[:, None], box.offsets()[None])[..., 0])[..., :2]


def corners(states: Sequence[SoleState], box: SoleBox) -> np.ndarray:
    """The (4 n, 2) corners of one step's loaded soles: the support polygon's points (its
    convex hull, ``stability.sole_polygon``, is the polygon; the margin needs their x only)."""
    return _corners(states, box).reshape(-1, 2) if len(states) else np.zeros((0, 2))


def sagittal_margins(zmps: Sequence[float | None], states: Sequence[Sequence[SoleState]],
                     box: SoleBox) -> np.ndarray:
    """Each step's fore-aft ZMP margin (m, + inside) in its loaded soles' x-extent, as
    ``stability.sagittal_margin`` gives it; -inf for a step without a ZMP or a loaded sole."""
    out = np.full(len(zmps), -np.inf)
    steps = [k for k, (z, s) in enumerate(zip(zmps, states)) if z is not None and len(s)]
    if not steps:
        return out
    flat = [sole for k in steps for sole in states[k]]
    xs = _corners(flat, box)[..., 0]
    first = np.cumsum([0] + [len(states[k]) for k in steps[:-1]])
    lo = np.minimum.reduceat(xs.min(axis=1), first)
    hi = np.maximum.reduceat(xs.max(axis=1), first)
    x = np.array([zmps[k] for k in steps], dtype=float)
    out[steps] = np.minimum(x - lo, hi - x)
    return out
