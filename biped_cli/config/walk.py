"""Walk settings: the walking controller, its stop decision and the mission's limits.

Thesis numbers carry their section; the rest were measured with the walking prototype and
``benchmarks/walk_positions.py`` (``docs/walk.md``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

TRAJECTORIES = ("tables", "gait")
GUIDES = ("auto", "sagittal", "none")
ROBOTS = ("thesis10", "biped12")
# the guide each robot walks with when walk.guide is auto: the thesis robot cannot balance
# sideways (no ankle roll), the 12-DOF robot balances itself
ROBOT_GUIDE = {"thesis10": "sagittal", "biped12": "none"}


def _f(default: Any, help: str, source: str = "our choice (measured, docs/walk.md)") -> Any:
    """A dataclass field with help text and where its default comes from."""
    return field(default=default, metadata={"help": help, "source": source})


@dataclass(frozen=True)
class WalkConfig:
    """Walk section of the configuration (thesis 5.4, Table 5.1, 8.1 step 8)."""

    period_s: float = _f(1.6, "gait period of the walk (s); the waypoints keep their share",
                         "App. D gait (0.8 s) slowed for this 42 kg robot, measured")
    robot: str = _f("thesis10", "thesis10 (the thesis's 10-DOF legs, on the sagittal guide, "
                    "walking the learned tables) or biped12 (12 DOF, beyond the thesis: ankle "
                    "roll, balances itself and turns; the free walker, free: settings)",
                    "thesis 3.1 / Table 3.2; README The free walk")
    trajectory: str = _f("tables", "tables (learned lookup tables -> strides) or gait (the "
                         "continuous thesis gait, the ablation)", "thesis 8.1; docs/walk.md")
    guide: str = _f("auto", "auto (the robot's own: sagittal for thesis10, none for biped12), "
                    "sagittal (planarizing guide) or none (thesis10 falls sideways: no ankle "
                    "roll)", "urdf/README.md")
    table_strides: int = _f(50, "learning episodes per segment table", "thesis 9.3.2 strides")
    position_gain: float = _f(0.3, "motor position gain while walking")
    velocity_gain: float = _f(1.0, "motor velocity gain while walking")
    max_joint_speed_rad_s: float = _f(6.0, "joint speed limit while walking (rad/s)",
                                      "urdf/biped.urdf velocity limit")
    stand_s: float = _f(0.5, "stand still on both feet before walking (s)", "thesis 5.4.2")
    blend_cycles: float = _f(0.25, "gait amplitude ramps 0 -> 1 over this many periods (a slow "
                             "ramp scissors the loaded feet: both slide back ~0.07 m unseen)")
    pitch_p: float = _f(0.5, "torso-pitch P: hip target change per rad of torso pitch",
                        "thesis Table 5.1 (balance); gain measured")
    zmp_rad_per_m: float = _f(0.05, "ZMP compensator: stance-ankle change per m of filtered ZMP "
                              "ahead of the sole centre", "thesis Table 5.1, eq. 5.16")
    zmp_filter_s: float = _f(0.05, "low-pass time constant of the measured ZMP (s)")
    zmp_clip_deg: float = _f(5.0, "limit of the ZMP compensator's ankle offset (deg)")
    touchdown_force_n: float = _f(40.0, "a foot is loaded above this normal force (N)")
    touchdown_ticks: int = _f(5, "debounce: ticks above/below the force for a touchdown/lift")
    touchdown_phase: float = _f(0.425, "nominal touchdown, fraction of the swing leg's cycle",
                                "measured open loop: 0.68 s of 1.6 s")
    landing_gate: float = _f(0.04, "landing timing: the pattern pauses this far (fraction of "
                             "the period) past the nominal touchdown", "thesis Table 5.1")
    max_pause_s: float = _f(0.3, "longest landing-timing pause (s)", "thesis Table 5.1")
    landing_window: float = _f(0.25, "a touchdown counts only this close (fraction of the "
                               "period) before the gate (rejects bounces)")
    stop_s: float = _f(0.8, "stop blend to standing where the feet landed (s)", "thesis 5.4.2")
    settle_max_s: float = _f(2.0, "after the stop, wait at most this long to be still (s)")
    settle_speed_mps: float = _f(0.01, "still: torso speed below this (m/s)")
    max_walk_s: float = _f(60.0, "safety cap on walking time (s)")
    odo_slip_tables_m: float = _f(0.0215, "odometry, tables trajectory: stance-foot slide "
                                  "added to each FK step (m), calibrated once in simulation")
    odo_slip_gait_m: float = _f(0.021, "odometry, gait trajectory: stance-foot slide added to "
                                "each FK step (m), calibrated once in simulation")
    odo_slip_capped_tables_m: float = _f(-0.021, "odometry, tables trajectory: stance-foot "
                                         "slide of a step whose swing hip the ball guard held "
                                         "(m), calibrated once in simulation")
    odo_slip_capped_gait_m: float = _f(-0.0185, "odometry, gait trajectory: stance-foot slide of "
                                       "a step whose swing hip the ball guard held (m), "
                                       "calibrated once in simulation")
    stop_carry_m: float = _f(0.011, "how far the stop moves the leading toe (m), calibrated")
    swing_overshoot_m: float = _f(0.32, "ball guard: a swing's toe reaches this far past its "
                                  "landing (m), measured by FK")
    default_step_m: float = _f(0.17, "step length assumed before four steady steps (m)")
    stop_band_m: tuple[float, float] = _f((0.05, 0.30), "a walk has reached the ball when the "
                                          "leading toe stops this far from its surface (m)",
                                          "our choice (thesis 8.1 step 8: stop at the ball)")
    max_range_m: float = _f(3.5, "farthest ball (centre, m ahead) a walk sets out for")
    min_range_m: float = _f(0.5, "nearest ball (centre, m ahead): nearer is inside the stop "
                            "band already or the robot")
    max_lateral_m: float = _f(0.15, "largest sideways ball offset (m): the guided walk is "
                              "straight")
    fall_min_torso_z_m: float = _f(0.6, "fall test: torso origin below this (m; 0.96 standing)")
    fall_max_pitch_deg: float = _f(45.0, "fall test: torso pitch beyond this (deg)")
    ball_mass_kg: float = _f(0.43, "mass of the ball in the walking world (kg)",
                             "FIFA size 5 ball (0.41-0.45 kg)")
    tick_decimation: int = _f(4, "ticks.csv keeps every n-th physics step")

    relocalize: bool = _f(True, "look for the ball again from the live torso camera at every "
                          "touchdown and re-aim the stop", "thesis 8.1 step 2, 8.3")
    look_size_px: tuple[int, int] = _f((320, 240), "torso-camera frame size of a look at a near "
                                       "ball (px); renders 4x faster than the full size")
    look_full_size_beyond_m: float = _f(2.0, "a ball estimated farther than this (m) is looked "
                                        "at in the full vision.image_width x image_height")
    lost_after_misses: int = _f(2, "the ball is lost after this many touchdowns in a row at "
                                "which it should be in view but is not found")
    kick: bool = _f(False, "after a reached stop, step the trailing leg through into the ball "
                    "and report how far it rolled (locomotion.kick)", "thesis 8.1: kick if "
                    "possible")
    kick_through_m: float = _f(0.08, "the kicking toe aims this far past the ball's seen near "
                               "surface (m)")
    kick_roll_max_s: float = _f(4.0, "after the kick, watch the ball roll at most this long (s)")
    gif_fps: float = _f(3.0, "frames per simulated second in walk.gif (0: no GIF)")
    gif_size_px: tuple[int, int] = _f((240, 180), "size of each walk.gif panel (px)")

    stop_aim_tables_m: float = _f(
        0.16, "tables trajectory: the gap (m) the stop decision aims for, the band's middle less "
        "the stops' mean bias", "calibrated: 0.175 - 0.014 on the grid D + 0.03 (docs/walk.md)")
    stop_aim_gait_m: float = _f(
        0.115, "gait trajectory: the gap (m) the stop decision aims for, the band's middle less "
        "the stops' mean bias", "calibrated: 0.175 - 0.060 on the grid D + 0.03 (docs/walk.md)")

    def validate(self) -> list[str]:
        """Human-readable problems with these settings (empty when fine)."""
        problems = []
        if self.trajectory not in TRAJECTORIES:
            problems.append(f"walk.trajectory must be tables or gait, got {self.trajectory!r}")
        if self.guide not in GUIDES:
            problems.append(f"walk.guide must be auto, sagittal or none, got {self.guide!r}")
        if self.robot not in ROBOTS:
            problems.append(f"walk.robot must be thesis10 or biped12, got {self.robot!r}")
        elif self.robot == "biped12" and self.guide == "sagittal":
            problems.append("walk.guide sagittal is for robot thesis10: biped12 balances "
                            "itself (use --guide none or auto)")
        positive = ("period_s", "position_gain", "max_joint_speed_rad_s", "stop_s",
                    "touchdown_force_n", "max_walk_s", "max_range_m", "zmp_filter_s",
                    "fall_min_torso_z_m", "fall_max_pitch_deg", "default_step_m", "ball_mass_kg",
                    "kick_through_m", "kick_roll_max_s")
        problems += [f"walk.{n} must be > 0, got {getattr(self, n)}" for n in positive
                     if not getattr(self, n) > 0]
        for name in ("table_strides", "touchdown_ticks", "tick_decimation"):
            if getattr(self, name) < 1:
                problems.append(f"walk.{name} must be >= 1, got {getattr(self, name)}")
        lo, hi = self.stop_band_m
        if not 0 <= lo < hi:
            problems.append(f"walk.stop_band_m must satisfy 0 <= low < high, got [{lo}, {hi}]")
        if not 0 < self.min_range_m < self.max_range_m:
            problems.append("walk.min_range_m must be > 0 and below walk.max_range_m")
        if not 0 < self.touchdown_phase < 1:
            problems.append(f"walk.touchdown_phase must be in (0, 1), got {self.touchdown_phase}")
        if self.lost_after_misses < 1:
            problems.append(f"walk.lost_after_misses must be >= 1, got {self.lost_after_misses}")
        if not 0 <= self.gif_fps <= 30:
            problems.append(f"walk.gif_fps must be in 0..30, got {self.gif_fps}")
        if not all(16 <= v <= 1280 for v in self.gif_size_px):
            problems.append(f"walk.gif_size_px must be 16..1280 px each, got {self.gif_size_px}")
        return problems

    @property
    def guide_mode(self) -> str:
        """The guide this walk uses: walk.guide, with auto resolved by the robot."""
        return ROBOT_GUIDE.get(self.robot, "sagittal") if self.guide == "auto" else self.guide

    @property
    def aim_gap_m(self) -> float:
        """The gap the stop decision aims for (m), by trajectory."""
        return self.stop_aim_tables_m if self.trajectory == "tables" else self.stop_aim_gait_m

    @property
    def band_centre_m(self) -> float:
        """The gap the stop decision aims for (m): the middle of the stop band."""
        return 0.5 * (self.stop_band_m[0] + self.stop_band_m[1])
