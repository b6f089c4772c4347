"""What a walk leaves in memory: one record per stride, one row per physics step, the outcome.

Workbooks, CSV and plots are rendered from these afterwards (``outputs.walk``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from biped_cli.locomotion.protocol import Outcome
from biped_cli.sim.model import JOINT_NAMES

STAGES = {"stand": 0, "walk": 1, "stop": 2, "still": 3, "kick": 4}
TICK_FIELDS = (
    ("t_s", "phase_s", "stage", "torso_x_m", "torso_z_m", "torso_pitch_deg", "zmp_x_m",
     "zmp_margin_m", "force_left_n", "force_right_n", "contact_left", "contact_right",
     "ball_x_m", "ball_y_m")
    + tuple(f"cmd_{n}_deg" for n in JOINT_NAMES)
    + tuple(f"q_{n}_deg" for n in JOINT_NAMES)
)


@dataclass
class StrideRecord:
    """One step: the swing of ``leg`` from ``start_s`` to its touchdown (or the walk's end)."""

    stride: int
    leg: str
    start_s: float
    end_s: float = float("nan")
    torso_x_m: float = float("nan")
    step_m: float = float("nan")  # true ankle-to-ankle advance at the touchdown
    step_odo_m: float = float("nan")
    est_distance_m: float = float("nan")  # odometry: leading toe to the seen ball's surface
    true_distance_m: float = float("nan")  # simulation: leading toe to the ball's surface
    ball_found: bool = True
    min_zmp_margin_m: float = float("inf")
    max_pitch_deg: float = 0.0
    foot_xy_m: tuple[float, float] = (float("nan"), float("nan"))  # where the foot landed
    fell: bool = False


@dataclass
class WalkResult:
    """The outcome of a walk and its records."""

    outcome: Outcome  # reached, fell, ball_lost, missed (unreachable: decided before walking)
    fall_reason: str | None
    strides: list[StrideRecord]
    ticks: dict[str, np.ndarray]
    stop_gap_m: float
    distance_walked_m: float
    ball_moved_m: float
    ball_touched: bool
    end_speed_mps: float
    sim_s: float
    wall_s: float
    foot_m: tuple[float, float] = (0.15, 0.09)  # sole ahead of / behind the ankle (m)
    looks: list = field(default_factory=list)  # re-localizations: t, expected, found, x
    film: Sequence = field(default_factory=list)  # (t_s, side view RGB, last torso view RGB)
    kick: dict | None = None  # the kick after a reached stop (locomotion.kick), if asked

    @property
    def falls(self) -> int:
        """Number of falls (0 or 1: a fall ends the walk)."""
        return int(self.fall_reason is not None)


@dataclass
class FreeStride:
    """One step of the free walk: the swing of ``leg`` until its touchdown."""

    stride: int
    leg: str
    start_s: float
    end_s: float = float("nan")
    foot_true: tuple[float, float, float] = (float("nan"),) * 3  # x, y (m), yaw (deg)
    foot_est: tuple[float, float, float] = (float("nan"),) * 3  # the robot's belief
    step_m: float = float("nan")  # true ankle-to-ankle distance at the touchdown
    adjusted_m: float = 0.0  # capture-point step adjustment of this landing
    looked: bool = False
    ball_found: bool = False
    est_gap_m: float = float("nan")  # the robot's estimate of the distance still to walk
    min_zmp_margin_m: float = float("inf")  # CoP inside the soles' support polygon
    max_tilt_deg: float = 0.0
    fell: bool = False


@dataclass
class FreeWalkResult:
    """The outcome of a free walk and its records."""

    outcome: Outcome
    reason: str | None
    strides: list[FreeStride]
    ticks: dict[str, np.ndarray]
    stages: list[str]
    stop_gap_m: float
    heading_error_deg: float
    ball_moved_m: float
    ball_touched: bool
    distance_walked_m: float
    sim_s: float
    wall_s: float
    looks: list
    film: list
    push: dict | None
    turned_deg: float
    foot_m: tuple[float, float, float]  # sole ahead of / behind the ankle, half width (m)

    @property
    def falls(self) -> int:
        """Number of falls (0 or 1: a fall ends the walk)."""
        return int(self.outcome is Outcome.FELL)
