"""The scenario: the ball's detected position names the lookup tables (thesis 9.3.1, 9.4.3).

A ball seen at a known position (rounded to ``vision.scenario_grid_m``) reuses the stored
tables, so execution needs no relearning. A moved ball is a new scenario and learns from scratch.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from biped_cli.config import Config
from biped_cli.config.vision import VisionConfig

AUTO = "auto"


@dataclass(frozen=True)
class Sighting:
    """What detection saw: the scenario key and the summary written to detection.json."""

    scenario: str
    summary: dict
    folder: Path


def detection_folder(results: Path, vision: VisionConfig, ball_xy=None, rotation_deg: float = 0.0,
                     scene_path: Path | None = None, reference_path: Path | None = None,
                     camera_params: dict | None = None) -> Path:
    """Where a detection writes its figures: named by the scene (the requested ball pose, or
    the photo's name), the detector, and a fingerprint of everything else that changes the
    answer (every vision setting, the photo's and the reference's bytes, the camera)."""
    ident = {"vision": dataclasses.asdict(vision), "camera": camera_params or {},
             "ball_xy": None if ball_xy is None else [float(v) for v in ball_xy],
             "rotation_deg": float(rotation_deg)}
    for key, path in (("scene", scene_path), ("reference", reference_path)):
        if path is not None and Path(path).is_file():
            ident[key] = hashlib.sha256(Path(path).read_bytes()).hexdigest()
        elif path is not None:
            ident[key] = str(path)
    digest = hashlib.sha256(json.dumps(ident, sort_keys=True).encode()).hexdigest()[:8]
    if scene_path is not None:
        name = f"detect-{Path(scene_path).stem}"
    else:
        x, y = (float(v) for v in ball_xy)
        name = f"detect-ball-x{x:.2f}-y{y:.2f}-r{rotation_deg:g}"
    return Path(results) / f"{name}-{vision.detector}-{digest}"


def detect_ball(vision, results: Path, ball_xy=None, rotation_deg: float = 0.0,
                scene_path: Path | None = None, reference_path: Path | None = None,
                camera: dict | None = None) -> tuple[dict, Path]:
    """``biped detect``: find the ball in a rendered view or a photo; (summary, folder)."""
    from biped_cli.experiments.detection import run_detection  # OpenCV only when asked

    xy = tuple(vision.ball_default_xy if ball_xy is None else ball_xy)
    # the run folder is created only when there is something to write (not on bad input)
    folder = detection_folder(results, vision, None if scene_path else xy, rotation_deg,
                              scene_path, reference_path, camera or None)
    summary = run_detection(
        vision, ball_xy=xy, rotation_deg=rotation_deg, out_dir=folder, scene_path=scene_path,
        reference_path=reference_path, camera_params=camera or None,
    )
    return summary, folder


def sight(config: Config, results: Path, ball_xy=None, rotation_deg: float = 0.0) -> Sighting:
    """Render the torso-camera view, find the ball, and name the scenario by its position.

    Raises ``NotFoundError`` (exit 10) when no ball is found: learning never starts on a guess.
    """
    from biped_cli.experiments.detection import run_detection  # OpenCV only when asked

    xy = tuple(config.vision.ball_default_xy if ball_xy is None else ball_xy)
    folder = detection_folder(results, config.vision, xy, rotation_deg)
    summary = run_detection(config.vision, ball_xy=xy, rotation_deg=rotation_deg, out_dir=folder)
    return Sighting(summary["scenario"], summary, folder)


def with_scenario(config: Config, scenario: str) -> Config:
    """``config`` with its run's scenario key replaced."""
    return dataclasses.replace(config, run=dataclasses.replace(config.run, scenario=scenario))


def run_in_scenario(config: Config, req, progress=None, ball_xy=None, rotation_deg: float = 0.0):
    """Run ``req``; with scenario ``auto``, detect the ball first and key the tables by it.

    An execution run in a scenario never seen before learns it from scratch first (thesis
    9.4.3). Returns (sighting or None, outcomes in the order they ran).
    """
    from biped_cli.experiments.dispatch import has_table, run  # the learning stack, when run

    if config.run.scenario != AUTO:
        return None, [run(config, req, progress)]
    seen = sight(config, req.results, ball_xy, rotation_deg)
    config = with_scenario(config, seen.scenario)
    keep = ("found", "detector", "localization", "scenario", "time_ms")
    req = dataclasses.replace(
        req,
        provenance={
            "detection": {k: seen.summary.get(k) for k in keep},
            "detection_folder": str(seen.folder),
        },
    )
    outcomes = []
    if req.phase == "execution" and not has_table(config, req):
        learn_req = dataclasses.replace(
            req, phase="learning", strides=req.table_strides or req.strides
        )
        outcomes.append(run(config, learn_req, progress))
    outcomes.append(run(config, req, progress))
    return seen, outcomes


def describe(seen: Sighting | None, outcomes) -> list[str]:
    """What the console says about a run (or a sighting and its runs), from their run.json."""
    lines = []
    if seen is not None:
        loc = seen.summary["localization"] or {}
        xyz = loc.get("world_xyz_m") or [float("nan")] * 2
        lines.append(
            f"ball at x={xyz[0]:.2f} y={xyz[1]:.2f} m -> scenario {seen.scenario}"
            + (" (new: learned from scratch)" if len(outcomes) > 1 else "")
        )
    for outcome in outcomes:
        info = outcome.info
        for name, p in info.get("parts", {}).items():
            lines.append(
                f"{name}: iterations first {p['first_iterations']}, min "
                f"{p['min_iterations']}, max {p['max_iterations']}; goal at "
                f"{p['goal_angle_deg']:.1f} deg"
            )
        table = info.get("table")
        if table:
            lines.append(
                f"followed the table learned with seed {table['seed']} ({table['strides']} "
                "strides)" + ("" if table.get("seed_matches", True) else
                              f"; none of seed {info['seed']}, so the newest")
            )
        if "summary" in info:
            h = info["summary"]
            lines.append(
                f"{info['joint']} {info['phase']}: {h['episodes']} episodes, iterations first "
                f"{h['first_iterations']}, min {h['min_iterations']}, max {h['max_iterations']}; "
                f"{outcome.timings_s['run_s']:.2f} s"
            )
        lines.append(f"wrote {outcome.folder}")
    return lines
