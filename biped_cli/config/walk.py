"""Walk settings: the walking controller, its stop decision and the mission's limits.

Thesis numbers carry their section; the rest were measured with the walking prototype and
``benchmarks/walk_positions.py`` (``docs/walk.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from biped_cli.config.limits import (
    MAX_GIF_FPS,
    MAX_GIF_PX,
    MAX_IMAGE_PX,
    MAX_PERIOD_S,
    MAX_PHASE_S,
    MAX_STRIDES,
    MAX_WALK_S,
    film_problems,
)
from biped_cli.config.ranges import check_ranges, ranged

TRAJECTORIES = ("tables", "gait")
GUIDES = ("auto", "sagittal", "none")
ROBOTS = ("thesis10", "biped12")
# the guide each robot walks with when walk.guide is auto: the thesis robot cannot balance
# sideways (no ankle roll), the 12-DOF robot balances itself
ROBOT_GUIDE = {"thesis10": "sagittal", "biped12": "none"}
WINDOW_SOURCE = "our choice (measured: README, How long a walk takes)"
OPEN = {"lo_open": True}  # a range whose low end is excluded: > lo


@dataclass(frozen=True)
class PerTrajectory:
    """One number per trajectory, ``{tables: .., gait: ..}`` in YAML; its field's range holds
    for each (``config.ranges.check_ranges``)."""

    tables: float
    gait: float

    def of(self, trajectory: str) -> float:
        """The number for ``trajectory`` (tables or gait)."""
        return self.tables if trajectory == "tables" else self.gait


def _f(default: Any, help: str, source: str = "our choice (measured, docs/walk.md)",
       **allowed: Any) -> Any:
    """A dataclass field with help text, where its default comes from, and its range
    (``lo``, ``hi``, ``lo_open``, ``hi_open`` or ``choices``; checked by ``validate``)."""
    return ranged(default, help, source, **allowed)


@dataclass(frozen=True)
class WalkConfig:
    """Walk section of the configuration (thesis 5.4, Table 5.1, 8.1 step 8)."""

    period_s: float = _f(1.6, "gait period of the walk (s); the waypoints keep their share",
                         "App. D gait (0.8 s) slowed for this 42 kg robot, measured",
                         lo=0, hi=MAX_PERIOD_S, **OPEN)
    robot: str = _f("biped12", "biped12 (12 DOF, beyond the thesis: ankle roll, balances "
                    "itself and turns; the free walker, free: settings) or thesis10 (the "
                    "thesis's 10-DOF legs, on the sagittal guide, walking the learned tables: "
                    "the faithful walk)", "thesis 3.1 / Table 3.2; README The free walk: the "
                    "default since its bars hold (issue 16)", choices=ROBOTS)
    trajectory: str = _f("tables", "tables (learned lookup tables -> strides) or gait (the "
                         "continuous thesis gait, the ablation)", "thesis 8.1; docs/walk.md",
                         choices=TRAJECTORIES)
    guide: str = _f("auto", "auto (the robot's own: sagittal for thesis10, none for biped12), "
                    "sagittal (planarizing guide) or none (thesis10 falls sideways: no ankle "
                    "roll)", "urdf/README.md", choices=GUIDES)
    table_strides: int = _f(50, "learning episodes per segment table", "thesis 9.3.2 strides",
                            lo=1, hi=MAX_STRIDES)
    position_gain: float = _f(0.3, "motor position gain while walking", lo=0, hi=10, **OPEN)
    velocity_gain: float = _f(1.0, "motor velocity gain while walking", lo=0, hi=10)
    max_joint_speed_rad_s: float = _f(6.0, "joint speed limit while walking (rad/s)",
                                      "urdf/biped.urdf velocity limit", lo=0, hi=100, **OPEN)
    stand_s: float = _f(0.5, "stand still on both feet before walking (s)", "thesis 5.4.2",
                        lo=0, hi=MAX_PHASE_S)
    blend_cycles: float = _f(0.25, "gait amplitude ramps 0 -> 1 over this many periods (a slow "
                             "ramp scissors the loaded feet: both slide back ~0.07 m unseen)",
                             lo=0, hi=20, **OPEN)
    pitch_p: float = _f(0.5, "torso-pitch P: hip target change per rad of torso pitch",
                        "thesis Table 5.1 (balance); gain measured", lo=0, hi=10)
    zmp_rad_per_m: float = _f(0.05, "ZMP compensator: stance-ankle change per m of filtered ZMP "
                              "ahead of the sole centre", "thesis Table 5.1, eq. 5.16", lo=0, hi=10)
    zmp_filter_s: float = _f(0.05, "low-pass time constant of the measured ZMP (s)",
                             lo=0, hi=10, **OPEN)
    zmp_clip_deg: float = _f(5.0, "limit of the ZMP compensator's ankle offset (deg)", lo=0, hi=45)
    touchdown_force_n: float = _f(40.0, "a foot is loaded above this normal force (N)",
                                  lo=0, hi=10_000, **OPEN)
    touchdown_ticks: int = _f(5, "debounce: ticks above/below the force for a touchdown/lift",
                              lo=1, hi=1000)
    touchdown_phase: float = _f(0.425, "nominal touchdown, fraction of the swing leg's cycle",
                                "measured open loop: 0.68 s of 1.6 s",
                                lo=0, hi=1, lo_open=True, hi_open=True)
    landing_gate: float = _f(0.04, "landing timing: the pattern pauses this far (fraction of "
                             "the period) past the nominal touchdown", "thesis Table 5.1",
                             lo=0, hi=1, hi_open=True)
    max_pause_s: float = _f(0.3, "longest landing-timing pause (s)", "thesis Table 5.1",
                            lo=0, hi=MAX_PHASE_S)
    landing_window: float = _f(0.25, "a touchdown counts only this close (fraction of the "
                               "period) before the gate (rejects bounces)", lo=0, hi=1, **OPEN)
    stop_s: float = _f(0.8, "stop blend to standing where the feet landed (s)", "thesis 5.4.2",
                       lo=0, hi=MAX_PHASE_S, **OPEN)
    settle_max_s: float = _f(2.0, "after the stop, wait at most this long to be still (s)",
                             lo=0, hi=MAX_PHASE_S)
    settle_speed_mps: float = _f(0.01, "still: torso speed below this (m/s)", lo=0, hi=1, **OPEN)
    max_walk_s: float = _f(60.0, "safety cap on walking time (s)", lo=0, hi=MAX_WALK_S, **OPEN)
    odo_slip_m: PerTrajectory = _f(PerTrajectory(tables=0.0215, gait=0.021), "odometry, per "
                                   "trajectory: stance-foot slide added to each FK step (m), "
                                   "calibrated once in simulation", lo=-0.1, hi=0.1)
    odo_slip_capped_m: PerTrajectory = _f(PerTrajectory(tables=-0.021, gait=-0.0185), "odometry, "
                                          "per trajectory: stance-foot slide of a step whose "
                                          "swing hip the ball guard held (m), calibrated once in "
                                          "simulation", lo=-0.1, hi=0.1)
    stop_carry_m: float = _f(0.011, "how far the stop moves the leading toe (m), calibrated",
                             lo=-0.2, hi=0.2)
    swing_overshoot_m: float = _f(0.32, "ball guard: a swing's toe reaches this far past its "
                                  "landing (m), measured by FK", lo=0, hi=1)
    default_step_m: float = _f(0.17, "step length assumed before four steady steps (m)",
                               lo=0, hi=1, **OPEN)
    stop_band_m: tuple[float, float] = _f((0.05, 0.30), "a walk has reached the ball when the "
                                          "leading toe stops this far from its surface (m)",
                                          "our choice (thesis 8.1 step 8: stop at the ball)",
                                          lo=0, hi=5)
    max_range_m: float = _f(3.3, "farthest ball (centre, m ahead) the guided walk sets out "
                            "for: at 3.4 m the camera no longer finds it",
                            "measured: 3.35 m reached, 3.4 m no ball found (docs/walk.md)",
                            lo=0, hi=50, **OPEN)
    min_range_m: float = _f(0.7, "nearest ball (centre, m ahead) the guided walk sets out for: "
                            "nearer, the first step reaches it",
                            "measured: 0.6 m pushed the ball, 0.65 m stopped 0.26 m short "
                            "(docs/walk.md)", lo=0, hi=50, **OPEN)
    max_lateral_m: float = _f(0.15, "largest sideways ball offset (m): the guided walk is "
                              "straight", lo=0, hi=5)
    fall_min_torso_z_m: float = _f(0.6, "fall test: torso origin below this (m; 0.96 standing)",
                                   lo=0, hi=2, **OPEN)
    fall_max_pitch_deg: float = _f(45.0, "fall test: torso pitch beyond this (deg)",
                                   lo=0, hi=90, **OPEN)
    ball_mass_kg: float = _f(0.43, "mass of the ball in the walking world (kg)",
                             "FIFA size 5 ball (0.41-0.45 kg)", lo=0, hi=100, **OPEN)
    tick_decimation: int = _f(4, "ticks.csv keeps every n-th physics step", lo=1, hi=10_000)

    relocalize: bool = _f(True, "look for the ball again from the live torso camera at every "
                          "touchdown and re-aim the stop", "thesis 8.1 step 2, 8.3")
    look_size_px: tuple[int, int] = _f((320, 240), "torso-camera frame size of a look at a near "
                                       "ball (px); renders 4x faster than the full size",
                                       lo=16, hi=MAX_IMAGE_PX)
    look_full_size_beyond_m: float = _f(2.0, "a ball estimated farther than this (m) is looked "
                                        "at in the full vision.image_width x image_height",
                                        lo=0, hi=50)
    look_window_radii: float = _f(6.0, "a look with a ball estimate renders and searches only "
                                  "a square window of its frame around the ball's predicted "
                                  "pixel, this many predicted ball radii across plus the "
                                  "margin, and the whole frame if the window finds nothing "
                                  "(0: always the whole frame)", WINDOW_SOURCE, lo=0, hi=100)
    look_window_margin_px: int = _f(24, "px the window adds on each side for the error of the "
                                    "robot's own camera pose estimate", WINDOW_SOURCE, lo=0,
                                    hi=MAX_IMAGE_PX)
    look_window_px: tuple[int, int] = _f((64, 320), "the window's side (px) at least and at "
                                         "most", WINDOW_SOURCE, lo=16, hi=MAX_IMAGE_PX)
    lost_after_misses: int = _f(2, "the ball is lost after this many touchdowns in a row at "
                                "which it should be in view but is not found", lo=1, hi=1000)
    kick: bool = _f(False, "after a reached stop, step the trailing leg through into the ball "
                    "and report how far it rolled (locomotion.kick)", "thesis 8.1: kick if "
                    "possible")
    kick_through_m: float = _f(0.08, "the kicking toe aims this far past the ball's seen near "
                               "surface (m)", lo=0, hi=1, **OPEN)
    kick_roll_max_s: float = _f(4.0, "after the kick, watch the ball roll at most this long (s)",
                                lo=0, hi=MAX_PHASE_S, **OPEN)
    gif_fps: float = _f(8.0, "frames per simulated second in walk.gif, played at that rate "
                        "(0: no GIF)", "our choice: a rate a person can follow",
                        lo=0, hi=MAX_GIF_FPS)
    gif_size_px: tuple[int, int] = _f((320, 240), "size of each of walk.gif's two panels (px)",
                                      "our choice: the film 640 px wide", lo=16, hi=MAX_GIF_PX)

    stop_aim_m: PerTrajectory = _f(
        PerTrajectory(tables=0.16, gait=0.115), "per trajectory: the gap (m) the stop decision "
        "aims for, the band's middle less the stops' mean bias", "calibrated: tables 0.175 - "
        "0.014, gait 0.175 - 0.060 on the grid D + 0.03 (docs/walk.md)", lo=0, hi=2)

    def validate(self) -> list[str]:
        """Human-readable problems with these settings (empty when fine): every field's range
        from its metadata, then what relates fields to each other."""
        problems = check_ranges("walk", self)
        if self.robot == "biped12" and self.guide == "sagittal":
            problems.append("walk.guide sagittal is for robot thesis10: biped12 balances "
                            "itself (use --guide none or auto)")
        if self.robot == "biped12" and self.kick:
            problems.append("walk.kick is the thesis walk's: add --robot thesis10")
        if self.robot == "biped12" and self.trajectory == "gait":
            problems.append("walk.trajectory gait is the thesis walk's (the free walker has "
                            "no tables to ablate): add --robot thesis10")
        lo, hi = self.stop_band_m
        if not lo < hi:
            problems.append(f"walk.stop_band_m must satisfy 0 <= low < high, got [{lo}, {hi}]")
        if self.look_window_px[0] > self.look_window_px[1]:
            problems.append("walk.look_window_px must be [min, max] with min <= max, got "
                            f"{list(self.look_window_px)}")
        if not self.min_range_m < self.max_range_m:
            problems.append("walk.min_range_m must be > 0 and below walk.max_range_m")
        if not problems:
            problems += film_problems(self)
        return problems

    @property
    def guide_mode(self) -> str:
        """The guide this walk uses: walk.guide, with auto resolved by the robot."""
        return ROBOT_GUIDE.get(self.robot, "sagittal") if self.guide == "auto" else self.guide

    @property
    def aim_gap_m(self) -> float:
        """The gap the stop decision aims for (m), by trajectory."""
        return self.stop_aim_m.of(self.trajectory)

    @property
    def band_centre_m(self) -> float:
        """The gap the stop decision aims for (m): the middle of the stop band."""
        return 0.5 * (self.stop_band_m[0] + self.stop_band_m[1])
