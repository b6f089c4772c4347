"""What the thesis walk's robot senses (``Readings``), and of its own progress: filtered
touchdowns and odometry.

Odometry uses foot placements only (encoders, IMU pitch), never the simulator's positions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped_cli.sim.model import OTHER
from biped_cli.sim.walkworld import FootLoads, WalkWorld


@dataclass(frozen=True)
class Readings:
    """One instant's sensors of the thesis robot: encoders by URDF joint name (rad), the IMU's
    torso pitch (rad, + forward) and pitch rate (rad/s), and the foot force sensors."""

    t_s: float
    q: dict[str, float]
    pitch: float
    rate: float
    loads: FootLoads

    def leg(self, side: str, joints) -> dict[str, float]:
        """One leg's encoder angles, keyed by the model's joint names (without the side)."""
        return {j: self.q[f"{side}_{j}"] for j in joints}


def read(world: WalkWorld) -> Readings:
    """Read every sensor of the thesis robot once."""
    pitch, rate = world.torso_pitch()
    return Readings(world.sim_time_s, world.joint_angles_rad(), pitch, rate, world.foot_loads())



class ContactFilter:
    """Debounced foot contact: loaded after n ticks above the force, lifted after n below."""

    def __init__(self, threshold_n: float, ticks: int, loaded: bool = True) -> None:
        self.threshold_n = threshold_n
        self.ticks = ticks
        self.loaded = loaded
        self._count = 0

    def update(self, force_n: float) -> bool:
        """Feed one force reading (N); True exactly at a filtered touchdown."""
        self._count = self._count + 1 if (force_n > self.threshold_n) != self.loaded else 0
        if self._count >= self.ticks:
            self.loaded = not self.loaded
            self._count = 0
            return self.loaded
        return False


class Odometry:
    """Distance walked, from where the feet land.

    At each touchdown the landing ankle is placed relative to the other ankle by leg FK of
    the encoder angles and IMU pitch. A stance foot slides forward a little in every stance
    (all the odometry error is that slip; FK at touchdown is within a millimetre), so each
    step is corrected by ``slip_m``, calibrated once against the simulation (docs/walk.md).
    A step whose swing hip was held by the ball guard slides differently (the stance foot
    slides back under the shorter swing), so it has its own ``capped_slip_m``.
    """

    def __init__(self, slip_m: float, ankle_to_toe_m: float, start_ankle_x: float = 0.0,
                 capped_slip_m: float | None = None):
        self.slip_m = slip_m
        self.capped_slip_m = slip_m if capped_slip_m is None else capped_slip_m
        self.ankle_to_toe_m = ankle_to_toe_m
        self.ankle = {"left": start_ankle_x, "right": start_ankle_x}
        self.leading = [start_ankle_x]

    def touchdown(self, landed: str, fk_dx_m: float, capped: bool = False) -> float:
        """Record ``landed`` touching down ``fk_dx_m`` ahead of the other ankle (its swing hip
        held by the ball guard if ``capped``); the step (m)."""
        step = fk_dx_m + (self.capped_slip_m if capped else self.slip_m)
        self.ankle[landed] = self.ankle[OTHER[landed]] + step
        self.leading.append(max(self.ankle.values()))
        return step

    @property
    def toe_x(self) -> float:
        """Estimated x (m) of the leading toe (feet flat)."""
        return max(self.ankle.values()) + self.ankle_to_toe_m

    def typical_step(self, default_m: float) -> float:
        """Median advance (m) of the leading ankle over the last four steps after the first
        two (the blend-in), or ``default_m`` before there are any."""
        adv = np.diff(self.leading)[2:][-4:]
        return float(np.median(adv)) if adv.size else default_m
