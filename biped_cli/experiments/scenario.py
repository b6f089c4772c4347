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

from biped_cli.config.schema import Config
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


def run_in_scenario(
    config: Config,
    req,
    progress=None,
    config_path: str | None = None,
    ball_xy=None,
    rotation_deg: float = 0.0,
):
    """Run ``req``; with scenario ``auto``, detect the ball first and key the tables by it.

    An execution run in a scenario never seen before learns it from scratch first (thesis
    9.4.3). Returns (sighting or None, outcomes in the order they ran).
    """
    from biped_cli.experiments.single import has_table, run

    if config.run.scenario != AUTO:
        return None, [run(config, req, progress, config_path)]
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
        outcomes.append(run(config, learn_req, progress, config_path))
    outcomes.append(run(config, req, progress, config_path))
    return seen, outcomes
