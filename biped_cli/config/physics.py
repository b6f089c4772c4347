"""Physics settings: one frozen dataclass, every field documented with its source."""

from __future__ import annotations

from dataclasses import dataclass, field, fields


def _f(default, help_text: str, source: str):
    return field(default=default, metadata={"help": help_text, "source": source})


@dataclass(frozen=True)
class LegValues:
    """One value per joint of a leg, by name (both legs use the same values)."""

    hip_yaw: float = 0.0
    hip_roll: float = 0.0
    hip_pitch: float = 0.0
    knee_pitch: float = 0.0
    ankle_pitch: float = 0.0

    def by_joint(self, side: str) -> dict[str, float]:
        """The values keyed by the URDF joint names of one leg (``left_hip_yaw`` ...)."""
        return {f"{side}_{f.name}": getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class PhysicsConfig:
    """How the PyBullet model is built, simulated, balanced and judged stable."""

    urdf: str | None = _f(
        None,
        "Robot model: unset (null) for the one shipped with biped (a copy of urdf/biped.urdf), "
        "or a path to your own URDF (relative to the current directory).",
        "thesis 3.1, Tables 3.1/3.2 (see urdf/README.md)",
    )
    time_step_s: float = _f(1.0 / 240.0, "Physics time step (s).", "our choice (PyBullet default)")
    solver_iterations: int = _f(50, "Constraint solver iterations per step.", "PyBullet default")
    gravity_mps2: float = _f(9.81, "Gravitational acceleration (m/s^2), along -z.", "physics")
    lateral_friction: float = _f(
        0.8,
        "Coulomb friction of feet and ground (PyBullet has one coefficient: the static one).",
        "App. D bipedalparameters.m mu_s = 0.8 (mu_k = 0.6 has no PyBullet equivalent)",
    )
    contact_stiffness_n_per_m: float = _f(
        0.0,
        "Foot/ground contact stiffness (N/m); 0 keeps PyBullet's rigid contact.",
        "our choice: App. D's 2500 N/m belongs to a centimetre-scale model of well under 1 kg "
        "and would sink this 42 kg robot by centimetres (urdf/README.md)",
    )
    contact_damping_n_s_per_m: float = _f(
        0.0,
        "Foot/ground contact damping (N s/m); used only with a non-zero stiffness.",
        "App. D contact_damping = 100 (applies with its stiffness only)",
    )
    joint_damping_n_m_s: float = _f(
        1.0, "Viscous damping of every joint (N m s/rad).", "App. D joint damping = 1"
    )
    position_gain: float = _f(
        0.2, "PyBullet position-control gain (Kp of the motor constraint).", "our choice"
    )
    velocity_gain: float = _f(
        1.0, "PyBullet position-control velocity gain (Kd of the motor constraint).", "our choice"
    )
    max_joint_speed_rad_s: float = _f(
        1.0, "Speed limit of a commanded joint move (rad/s).", "our choice (URDF allows 6)"
    )
    effort_limits_n_m: LegValues = _f(
        LegValues(60.0, 150.0, 150.0, 150.0, 100.0),
        "Motor torque limits (N m) per joint of each leg; never above the URDF's effort limits.",
        "our choice, equal to urdf/biped.urdf",
    )
    settle_velocity_rad_s: float = _f(
        0.05,
        "A move has settled when every joint and the torso rotate slower than this (rad/s).",
        "our choice",
    )
    max_settle_s: float = _f(
        1.5, "A move stops settling after this much simulated time (s).", "our choice"
    )
    settle_check_steps: int = _f(
        6, "Physics steps between settle checks and compensator updates.", "our choice"
    )
    zmp_margin_m: float = _f(
        0.01,
        "The ZMP must stay this far inside the support polygon (m).",
        "criterion thesis 4.7, 9.4.4; the 1 cm margin is our choice",
    )
    torso_tilt_limit_deg: float = _f(
        15.0,
        "Torso tilt from vertical beyond which the robot counts as fallen (deg).",
        "our choice",
    )
    torso_min_height_m: float = _f(
        0.75, "Torso origin height below which the robot counts as fallen (m).", "our choice"
    )
    support_leg: str = _f(
        "auto",
        "Leg that carries the robot while a joint learns: 'auto' (the other leg), 'left' or "
        "'right'.",
        "thesis 5.4.2 stages 1/3 (one leg lifted at a time)",
    )
    stand_deg: LegValues = _f(
        LegValues(),
        "Two-leg standing pose of both legs (deg).",
        "our choice (upright, Table 3.2 zero pose)",
    )
    swing_deg: LegValues = _f(
        LegValues(0.0, 0.0, 35.0, 70.0, 30.0),
        "Pose of the lifted (learning) leg's joints that are not learning and not fixed (deg); "
        "keeps the foot off the ground over every grid (urdf/README.md).",
        "our choice",
    )
    support_deg: LegValues = _f(
        LegValues(),
        "Starting pose of the support leg (deg); the ZMP compensator then moves its ankle "
        "pitch.",
        "our choice",
    )
    zmp_gain_sagittal_rad_per_m: float = _f(
        0.1,
        "ZMP compensator: change of the support ankle pitch per metre of forward CoM error, "
        "at every compensator update (rad/m); it moves the pelvis fore and aft over the sole.",
        "thesis Table 5.1 (ZMP compensator: the pelvis moves to hold the ZMP); gain our choice",
    )
    ankle_damping_s: float = _f(
        0.05,
        "Damping controller: support ankle target change per torso pitch rate (rad per "
        "rad/s = s).",
        "thesis Table 5.1 / eq. 5.15 (u_c = u - k_d theta_dot); k_d our choice",
    )
    sagittal_guide: bool = _f(
        True,
        "While a joint learns, a planarizing guide holds the torso's roll, yaw and sideways "
        "position, and stability is judged in the sagittal plane. Without it the one-leg "
        "stance falls sideways: the legs have no ankle roll (urdf/README.md).",
        "our choice (thesis 5.1: no ankle roll joint)",
    )
    stance_settle_s: float = _f(
        3.0, "Simulated time for the one-leg stance to settle before it is saved (s).",
        "our choice",
    )

    def validate(self) -> list[str]:
        """Human-readable problems with these values; empty when they are usable."""
        problems: list[str] = []
        positive = (
            "time_step_s", "gravity_mps2", "max_joint_speed_rad_s", "settle_velocity_rad_s",
            "max_settle_s", "torso_tilt_limit_deg", "position_gain", "stance_settle_s",
        )
        for name in positive:
            if not getattr(self, name) > 0:
                problems.append(f"physics.{name} must be > 0 (got {getattr(self, name)!r})")
        non_negative = (
            "lateral_friction", "contact_stiffness_n_per_m", "contact_damping_n_s_per_m",
            "joint_damping_n_m_s", "velocity_gain", "zmp_margin_m", "torso_min_height_m",
            "zmp_gain_sagittal_rad_per_m", "ankle_damping_s",
        )
        for name in non_negative:
            if not getattr(self, name) >= 0:
                problems.append(f"physics.{name} must be >= 0 (got {getattr(self, name)!r})")
        for name in ("solver_iterations", "settle_check_steps"):
            if getattr(self, name) < 1:
                problems.append(f"physics.{name} must be >= 1 (got {getattr(self, name)!r})")
        if self.time_step_s > 0.02:
            problems.append(f"physics.time_step_s must be <= 0.02 s (got {self.time_step_s})")
        if self.support_leg not in ("auto", "left", "right"):
            problems.append(
                f"physics.support_leg must be 'auto', 'left' or 'right' (got {self.support_leg!r})"
            )
        if self.urdf is not None and not self.urdf:
            problems.append("physics.urdf must name a URDF file, or be null for the shipped one")
        if any(e <= 0 for e in self.effort_limits_n_m.by_joint("left").values()):
            problems.append("physics.effort_limits_n_m must all be > 0")
        return problems

