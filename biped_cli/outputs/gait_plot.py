"""Render a gait pattern as a PNG: one curve per joint over one period, waypoints marked."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from biped_cli.errors import OutputError
from biped_cli.locomotion.gait import GaitPattern, angle_deg

_SAMPLES_PER_PERIOD = 400


def plot_gait(pattern: GaitPattern, path: str | os.PathLike[str]) -> Path:
    """Write a PNG of every joint's angle (deg) over one period (s) to path; return the path."""
    path = Path(path)
    t_s = np.linspace(0.0, pattern.period_s, _SAMPLES_PER_PERIOD)
    # The last sample is exactly one period; mod would wrap it to 0, so drop it and
    # close the curve with the last waypoint instead.
    t_s = t_s[:-1]

    # A bare Figure with an Agg canvas never touches pyplot's global state or a GUI backend.
    fig = Figure(figsize=(8, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    times_s = np.asarray(pattern.times_s, dtype=float)
    for joint in pattern.joints:
        waypoints = np.asarray(pattern.waypoints_deg[joint], dtype=float)
        curve = np.append(angle_deg(pattern, joint, t_s), waypoints[-1])
        (line,) = ax.plot(np.append(t_s, pattern.period_s), curve, label=joint)
        ax.plot(times_s, waypoints, "o", color=line.get_color())
    ax.set_title(f"Gait pattern: joint angles over one period ({pattern.period_s:g} s)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("joint angle (deg)")
    ax.set_xlim(0.0, pattern.period_s)
    ax.grid(True, alpha=0.3)
    ax.legend(title="joint (o = waypoint)")

    # Write beside the target and rename, so a crash never leaves a half-written PNG.
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise OutputError(f"cannot write gait plot to {path}: {exc.strerror or exc}") from exc
    try:
        with os.fdopen(fd, "wb") as handle:
            fig.savefig(handle, format="png", dpi=150)
        os.replace(tmp_name, path)
    except BaseException as exc:
        Path(tmp_name).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise OutputError(f"cannot write gait plot to {path}: {exc.strerror or exc}") from exc
        raise
    return path
