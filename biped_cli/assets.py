"""Files shipped inside the package (``biped_cli/data/``): the one place that knows where.

The URDF, the ball and ground textures, the reference image and the thesis's published values
are package data, so a wheel installed anywhere finds the same files as a source checkout.
"""

from __future__ import annotations

from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent / "data"
URDF_NAME = "biped.urdf"


def asset_path(name: str) -> Path:
    """Absolute path of a shipped file, e.g. ``asset_path("biped.urdf")``."""
    return DATA_DIR / name


def urdf_path(name: str = URDF_NAME) -> Path:
    """A shipped robot model (a copy of the repository's ``urdf/<name>``; the thesis robot by
    default)."""
    return asset_path(name)
