"""The robot model: the URDF's location, its sanity check, and the names the code relies on.

The default model is the package's own copy of ``urdf/biped.urdf`` (``biped_cli/data``), so a
wheel installed anywhere loads the same robot as a checkout. A path a user gives is taken as
given (relative to the current directory).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from biped_cli.assets import urdf_path
from biped_cli.errors import ModelError

PITCH_JOINTS = ("hip_pitch", "knee_pitch", "ankle_pitch")  # a leg's sagittal joints, hip down
LEG_JOINTS = ("hip_yaw", "hip_roll", *PITCH_JOINTS)
# the shipped robots: the thesis's 10-DOF legs, and the 12-DOF variant beyond the thesis
# (ankle roll, hip roll both ways, a wide stance; urdf/README.md)
ROBOTS = {"thesis10": "biped.urdf", "biped12": "biped12.urdf"}
SIDES = ("left", "right")
OTHER = {"left": "right", "right": "left"}  # each leg's other leg
JOINT_NAMES = tuple(f"{side}_{j}" for side in SIDES for j in LEG_JOINTS)
REQUIRED_LINKS = ("left_foot", "right_foot", "camera_link")


def other_side(side: str) -> str:
    """The other leg's side: ``"right"`` for ``"left"`` and the reverse."""
    if side not in OTHER:
        raise ValueError(f"side must be one of {', '.join(SIDES)}, got {side!r}")
    return OTHER[side]


def resolve_urdf(path: str | None, robot: str = "thesis10") -> Path:
    """The URDF to load: the shipped model of ``robot`` for None, else ``path`` (relative to
    the cwd)."""
    if path is None:
        if robot not in ROBOTS:
            raise ModelError(f"unknown robot {robot!r}; choose one of {', '.join(ROBOTS)}")
        return urdf_path(ROBOTS[robot])
    p = Path(path).expanduser()
    if p.is_file():
        return p.resolve()
    raise ModelError(
        f"URDF file not found: {path} (looked in {p.resolve()}); leave physics.urdf unset to "
        "use the robot shipped with biped"
    )


def check_urdf(path: Path) -> None:
    """Reject a file that is not a URDF before PyBullet prints C-level noise about it."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ModelError(f"URDF file {path} is not valid XML: {exc}") from None
    if root.tag != "robot" or root.find("link") is None:
        raise ModelError(f"URDF file {path} has no <robot> with links")


def leg_joint_names(side: str) -> tuple[str, ...]:
    """URDF names of one leg's five joints, hip yaw first."""
    return tuple(f"{side}_{j}" for j in LEG_JOINTS)
