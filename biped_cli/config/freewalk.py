"""Free-walk settings: the 12-DOF robot's walking controller and its sensors (``free:``).

None of this is in the thesis: its robot walks only on the sagittal guide. These are the
settings of the LIPM preview walker (``locomotion.freewalk``), measured with
``benchmarks/free_walk.py`` (README "The free walk").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from biped_cli.config.ranges import check_ranges, ranged

SOURCE = "our choice (measured, benchmarks/free_walk.py)"


def _f(default: Any, help: str, source: str = SOURCE, lo: float | None = None,
       hi: float | None = None) -> Any:
    """A dataclass field with help text, its source and its allowed range."""
    return ranged(default, help, source, lo=lo, hi=hi)


@dataclass(frozen=True)
class FreeWalkConfig:
    """The free walker (biped12): pattern, footsteps, feedback, sensors, the search turn."""

    hip_height_m: float = _f(0.70, "walking height: hip point above the ankle (m; 0.76 with "
                             "straight legs)", lo=0.5, hi=0.755)
    double_support_s: float = _f(0.12, "double support of each step (s)", lo=0.02, hi=1.0)
    single_support_s: float = _f(0.40, "single support (the swing) of each step (s)",
                                 lo=0.2, hi=1.5)
    first_shift_s: float = _f(0.8, "the first double support: the CoM shifts onto the first "
                              "stance foot (s)", lo=0.2, hi=3.0)
    max_step_m: float = _f(0.18, "longest step forward (m)", lo=0.0, hi=0.35)
    max_back_m: float = _f(0.05, "longest step backward (m)", lo=0.0, hi=0.15)
    max_side_m: float = _f(0.05, "longest sideways step of the walking frame (m)", lo=0.0,
                           hi=0.15)
    max_turn_deg: float = _f(12.0, "largest turn of one step, by hip yaw (deg)", lo=0.0, hi=25.0)
    stance_width_m: float = _f(0.22, "ankle-to-ankle distance across the stance (m; the hips "
                               "are 0.22 m apart)", lo=0.15, hi=0.35)
    step_height_m: float = _f(0.05, "swing foot lift (m)", lo=0.01, hi=0.15)
    zmp_ahead_m: float = _f(0.02, "the ZMP reference sits this far ahead of the stance ankle "
                            "(m; the sole's centre is 0.03 ahead)", lo=-0.05, hi=0.1)
    preview_s: float = _f(1.6, "preview horizon of the ZMP preview controller (s)",
                          "Kajita et al. 2003 (1.6 s)", lo=0.5, hi=3.0)
    com_p: float = _f(2.0, "CoM servo: commanded CoM moves this many m per m of CoM error",
                      lo=0.0, hi=10.0)
    com_d: float = _f(0.3, "CoM servo: and this many m per m/s of CoM velocity error (s)",
                      lo=0.0, hi=2.0)
    ankle_level_gain: float = _f(0.0, "stance ankles turn the estimated foot tilt back "
                                 "toward flat by this fraction (off: measured worse, 5/10 "
                                 "against 8/10 pushed walks reached)", lo=0.0, hi=3.0)
    step_adjust_gain: float = _f(1.0, "capture-point step adjustment: the landing moves by "
                                 "this fraction of the DCM error grown to touchdown", lo=0.0,
                                 hi=3.0)
    adjust_deadband_m: float = _f(0.02, "capture-point errors up to this size (m) move no "
                                  "landing", lo=0.0, hi=0.2)
    max_adjust_m: float = _f(0.08, "largest step adjustment (m)", lo=0.0, hi=0.25)
    replan_blend: float = _f(0.0, "at each touchdown the pattern's CoM state moves this "
                             "fraction of the way to the estimated one (off: measured worse, "
                             "the CoM servo turns the jump into a kick)", lo=0.0, hi=1.0)
    attitude_tau_s: float = _f(0.1, "the torso attitude: the gyro's rates integrated, roll "
                               "and pitch drawn toward the IMU's attitude with this time "
                               "constant (s; 0: the IMU's attitude as read, whose noise the "
                               "CoM servo turns into sole chatter)", lo=0.0, hi=10.0)
    position_gain: float = _f(0.6, "motor position gain (stiff position control)", lo=0.01,
                              hi=2.0)
    velocity_gain: float = _f(1.0, "motor velocity gain", lo=0.0, hi=2.0)
    max_joint_speed_rad_s: float = _f(10.0, "joint speed limit (rad/s)", lo=0.5, hi=20.0)
    spinning_friction: float = _f(0.03, "spinning friction of the soles (box soles otherwise "
                                  "slip in yaw on one or two corners)", lo=0.0, hi=1.0)
    stand_s: float = _f(1.0, "lower into the walking height on both feet first (s)", lo=0.2,
                        hi=5.0)
    settle_s: float = _f(1.0, "stand still after the last step before the stop is scored (s)",
                         lo=0.2, hi=5.0)
    stop_aim_m: float = _f(0.175, "the gap (m) the stop aims for: toe to the ball's surface",
                           "the middle of walk.stop_band_m", lo=0.0, hi=1.0)
    look_cut_max_radii: float = _f(0.15, "how far (ball radii) the ball's outline may run past "
                                   "the frame's edge and its look still count (0: wholly "
                                   "inside; the fit placer's circle on a near ball at the "
                                   "frame's foot runs 1-2 px past it)", lo=0.0, hi=0.5)
    search_turn_deg: float = _f(60.0, "ball not in view: turn in place by this much between "
                                "looks (deg), at most one full turn", lo=10.0, hi=90.0)
    imu_noise_deg: float = _f(0.2, "IMU attitude noise, one sigma per reading (deg)",
                              "typical MEMS IMU with attitude filter", lo=0.0, hi=5.0)
    imu_bias_deg: float = _f(0.3, "IMU attitude bias, one sigma, drawn once per walk (deg)",
                             "typical MEMS IMU", lo=0.0, hi=5.0)
    gyro_noise_deg_s: float = _f(0.5, "gyro noise, one sigma per reading (deg/s)",
                                 "typical MEMS gyro", lo=0.0, hi=20.0)
    gyro_bias_deg_s: float = _f(0.05, "gyro bias, one sigma, drawn once per walk (deg/s)",
                                 "a calibrated MEMS gyro", lo=0.0, hi=5.0)
    encoder_noise_deg: float = _f(0.05, "joint encoder noise, one sigma per reading (deg)",
                                  "a 12-bit magnetic encoder is 0.09 deg per count", lo=0.0,
                                  hi=2.0)
    cop_noise_m: float = _f(0.003, "sole centre-of-pressure sensor noise, one sigma (m)",
                            "a 6-axis foot force/torque sensor", lo=0.0, hi=0.05)
    max_walk_s: float = _f(120.0, "safety cap on one walk's simulated time (s)", lo=1.0,
                           hi=600.0)

    def validate(self) -> list[str]:
        """Human-readable problems with these settings (empty when fine)."""
        return check_ranges("free", self)
