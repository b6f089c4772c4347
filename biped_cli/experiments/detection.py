"""One detection run: render (or read) a scene, find the ball, localize it, write the outputs.

Outputs in ``out_dir``: the thesis figures (``fig9_8..fig9_11_*.png``), the scene that was
searched (``scene.png``), ``detection.json`` and ``Detection.xlsx`` (one row). A scene larger
than ``FIGURE_MAX_PX`` is drawn scaled down (``figure_scale`` in the JSON); the numbers are in
the scene's own pixels. The folder is built under a temporary name and renamed into place
whole (``atomic.atomic_dir``), like a run folder.

Localization (thesis 4.6, 5.3): the ball's centre pixel and radius become a world point by the
configured ranging (``vision.ranging``): ``camera``, the camera model alone (apparent size and
the ray against the ground, ``biped_cli.vision.ranging``), or ``depth``, the renderer's depth
buffer (an idealised sensor, labelled so) — and the distance is the ground distance from the
robot origin. The thesis's "bottom-left corner" is reported too, projected onto the ground.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, replace
from pathlib import Path

import cv2
import numpy as np

from biped_cli.assets import asset_path
from biped_cli.atomic import atomic_dir, atomic_path
from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError, NotFoundError, OutputError
from biped_cli.experiments import detection_accuracy as vision_accuracy
from biped_cli.experiments.detection_images import read_image, read_scene
from biped_cli.outputs.pngs import PngWriter
from biped_cli.outputs.sheets import add_sheet, workbook
from biped_cli.sim import scene
from biped_cli.vision import drawing, localization, ranging
from biped_cli.vision import features as vision

REFERENCE_PATH = asset_path("ball_reference.png")
FIGURE_MAX_PX = 1280  # scene.png and the figures of a larger photo are drawn scaled to this
XLSX_HEADERS = (
    "Scene", "Detector", "Keypoints Reference", "Keypoints Scene", "Matches", "Inliers",
    "Transform (2x3)", "Polygon (px)", "Pixel Position (u v)", "World Position (x y m)",
    "Distance (m)", "Time (ms)",
)  # fmt: skip


def scenario_key(world_xy, grid_m: float) -> str:
    """Lookup-store scenario name of a ball position rounded to the grid, e.g. ball_x1.50_y0.00."""
    if grid_m <= 0:
        raise ConfigError(f"scenario grid must be > 0 m, got {grid_m}")
    x, y = (round(float(v) / grid_m) * grid_m + 0.0 for v in world_xy[:2])
    return f"ball_x{x:.2f}_y{y:.2f}".replace("-0.00", "0.00")


def write_reference(cfg: VisionConfig, path: Path = REFERENCE_PATH) -> Path:
    """Render the ball close-up and save it as the reference image (BGRA PNG)."""
    image = scene.render_reference(cfg)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        tmp.write_bytes(cv2.imencode(".png", image)[1].tobytes())
    return path


def load_reference(cfg: VisionConfig, reference_path: Path | None = None) -> np.ndarray:
    """The user's reference image, or the shipped one (generated if missing)."""
    if reference_path is not None:
        return read_image(reference_path, "reference")
    if not REFERENCE_PATH.exists():
        write_reference(cfg)
    return read_image(REFERENCE_PATH, "reference")


def resolve_camera(cfg: VisionConfig, camera_params: dict | None) -> scene.CameraPose:
    """Camera pose: robot URDF / default, optionally overridden by camera_params.

    camera_params keys (all optional): source ("auto", "urdf", "default"), height_m,
    pitch_deg, forward_m — the last three build a default-style pose with those values.
    """
    params = dict(camera_params or {})
    unknown = set(params) - {"source", "height_m", "pitch_deg", "forward_m"}
    if unknown:
        raise ConfigError(f"unknown camera parameter(s): {', '.join(sorted(unknown))}")
    source = params.pop("source", "auto")
    if params:
        names = {"height_m": "camera_height_m", "pitch_deg": "camera_pitch_deg",
                 "forward_m": "camera_forward_m"}
        posed = replace(cfg, **{names[k]: float(v) for k, v in params.items()})
        problems = posed.validate()  # the same ranges as the config's (pitch, height)
        if problems:
            raise ConfigError(problems[0].replace("vision.camera_", "--camera-")
                              .replace("_deg", "").replace("_m ", " "))
        return scene.default_camera(posed)
    if source == "default":
        return scene.default_camera(cfg)
    if source == "urdf":
        return scene.robot_camera(cfg)
    if source != "auto":
        raise ConfigError(f"camera source {source!r}: use auto, urdf or default")
    return scene.robot_camera(cfg)


def _localize(cfg, det, shot, view, proj, width, height) -> dict:
    """The ball's world position by the configured ranging (camera model or depth buffer)."""
    depth = None if shot is None else shot.depth
    found = ranging.range_ball(det.centre_px, det.radius_px, view, proj, width, height, cfg,
                               depth)
    method = ranging.DEPTH_BUFFER if cfg.ranging == "depth" else ranging.CAMERA_MODEL
    corner = localization.localize_on_plane(*det.bottom_left_px, view, proj, width, height, 0.0)
    if found is None:
        return {"method": method, "world_xyz_m": None, "distance_m": None,
                "bottom_left_world_xy_m": None, "ranging": None}
    world = found.world_xyz_m
    return {"method": method, "world_xyz_m": list(world),
            "distance_m": localization.distance_from_robot(world[:2]),
            "bottom_left_world_xy_m": None if corner is None else [float(c) for c in corner[:2]],
            "idealised_sensor": method == ranging.DEPTH_BUFFER, "ranging": found.as_dict()}


def _ground_truth(cfg, shot, det, world) -> dict:
    if not shot.ball_mask.any():
        return {"ball_xy_m": list(shot.ball_xy), "ball_pixels": 0}
    gu, gv, r = vision_accuracy.true_centre_px(shot, cfg)
    out = {"ball_xy_m": list(shot.ball_xy), "centre_px": [gu, gv], "radius_px": r,
           "rotation_deg": shot.rotation_deg,
           "distance_m": localization.distance_from_robot(shot.ball_xy)}
    if det is not None:
        out["centre_error_radii"] = math.hypot(det.centre_px[0] - gu, det.centre_px[1] - gv) / r
    if world is not None:
        dx, dy = world[0] - shot.ball_xy[0], world[1] - shot.ball_xy[1]
        out["world_error_m"] = math.hypot(dx, dy)
        out["world_error_xy_m"] = [dx, dy]  # estimate minus truth
    return out


def _write_xlsx(path: Path, summary: dict) -> None:
    """Detection.xlsx: the thesis's columns, one row (header frozen, columns fitted)."""
    d, loc = summary.get("detection"), summary.get("localization") or {}
    fmt = lambda seq: " ".join(f"{v:.3f}" for v in seq)  # noqa: E731
    if d is None:
        row = [summary["scene"], summary["detector"], summary["reference_keypoints"],
               summary["scene_keypoints"], None, None, None, None, None, None, None,
               summary["time_ms"]]
    else:
        world = loc.get("world_xyz_m")
        row = [summary["scene"], d["detector"], d["n_reference_keypoints"],
               d["n_scene_keypoints"], d["n_matches"], d["n_inliers"],
               fmt(v for line in d["affine"] for v in line),
               "; ".join(fmt(p) for p in d["polygon_px"]), fmt(d["centre_px"]),
               None if world is None else fmt(world[:2]), loc.get("distance_m"),
               d["time_ms"]]
    try:
        with workbook(path, len(row)) as wb:
            add_sheet(wb, "Detection", XLSX_HEADERS, [row])
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None


def _scene(cfg: VisionConfig, camera, ball_xy, rotation_deg: float, scene_path):
    """(rendered shot or None, BGR image, view, projection, scene name) of a photo or render."""
    if scene_path is not None:
        image, (w, h) = read_scene(scene_path, max(FIGURE_MAX_PX, cfg.work_max_px))
        image = image[..., :3] if image.ndim == 3 else image
        view, proj = scene.camera_matrices(replace(cfg, image_width=w, image_height=h), camera)
        return None, image, view, proj, str(scene_path), (w, h)
    ball_xy = tuple(cfg.ball_default_xy if ball_xy is None else ball_xy)
    with scene.SceneRenderer(cfg, camera) as renderer:
        shot = renderer.render(ball_xy, rotation_deg)
    name = f"rendered ball x={ball_xy[0]:.2f} y={ball_xy[1]:.2f} rot={rotation_deg:g}"
    return shot, shot.bgr, shot.view, shot.projection, name, shot.bgr.shape[1::-1]


def run_detection(cfg: VisionConfig, ball_xy=None, rotation_deg: float = 0.0,
                  out_dir: Path = Path("results/detect"), scene_path: Path | None = None,
                  reference_path: Path | None = None, camera_params: dict | None = None) -> dict:
    """Render (or read) a scene, detect and localize the ball, write figures, JSON and XLSX.

    Returns the summary written to detection.json. Raises NotFoundError (after writing the
    outputs) when no ball is found, ConfigError for bad settings or images (then out_dir is
    not created).
    """
    problems = cfg.validate()
    if problems:
        raise ConfigError("; ".join(problems))
    out_dir = Path(out_dir)  # created only once there is something to write into it
    reference_img = load_reference(cfg, reference_path)
    reference = vision.prepare_reference(reference_img, cfg)
    camera = resolve_camera(cfg, camera_params)
    shot, scene_img, view, proj, scene_name, (width, height) = _scene(
        cfg, camera, ball_xy, rotation_deg, scene_path)
    image_scale = scene_img.shape[1] / width  # < 1 for a large JPEG decoded reduced
    det = _scaled(vision.detect(reference, scene_img, cfg), 1.0 / image_scale)
    if det is None:
        loc = None
    elif scene_path is not None and not camera_params:
        # a photo from an unknown camera: pixels only; metres would be a guess
        loc = {"method": "pixels only (give the camera height and pitch for metres)",
               "world_xyz_m": None, "distance_m": None, "bottom_left_world_xy_m": None}
    else:
        loc = _localize(cfg, det, shot, view, proj, width, height)
    world = None if loc is None else loc["world_xyz_m"]
    if det is None:
        scene_points = vision.strongest_points(scene_img, cfg)
        scene_points[:, :3] /= image_scale
    else:
        scene_points = det.scene_keypoints
    summary = {
        "scene": scene_name, "found": det is not None, "detector": cfg.detector,
        "reference_keypoints": len(reference.keypoints),
        "scene_keypoints": len(scene_points),
        "scene_keypoints_are": _scene_points_what(det),
        "camera": asdict(camera), "image_size_px": [width, height],
        "time_ms": None if det is None else det.time_ms,
        "detection": None if det is None else _detection_dict(det),
        "localization": loc,
        "scenario": None if world is None else scenario_key(world[:2], cfg.scenario_grid_m),
    }
    if shot is not None:
        summary["ground_truth"] = _ground_truth(cfg, shot, det, world)
    _write_outputs(out_dir, reference, reference_img, scene_img, det, scene_points, summary,
                   image_scale)
    if det is None:
        raise NotFoundError(f"no ball found in the scene; figures and detection.json are in "
                            f"{out_dir}")
    return summary


def _detection_dict(det: vision.Detection) -> dict:
    keep = ("detector", "n_reference_keypoints", "n_scene_keypoints", "n_matches", "n_inliers",
            "affine", "polygon_px", "bottom_left_px", "centre_px", "radius_px", "ncc",
            "region_px", "search", "work_scale", "time_ms", "view", "centre_source",
            "radius_source")
    return {k: getattr(det, k) for k in keep}


def _scene_points_what(det) -> str:
    """What the scene points in the console, detection.json and Fig 9.9 are."""
    if det is None or "whole-frame points" in det.search:  # at any search scale
        return "scene points of the whole frame"
    return "scene points of the candidate region"


def _scaled(det, c: float):
    """The detection with its pixel quantities multiplied by c (another image size)."""
    if det is None or c == 1.0:
        return det
    scale = lambda ps: tuple((float(x * c), float(y * c)) for x, y in ps)  # noqa: E731
    kps = det.scene_keypoints.copy()
    kps[:, :3] *= c
    return replace(det, polygon_px=scale(det.polygon_px), centre_px=scale([det.centre_px])[0],
                   bottom_left_px=scale([det.bottom_left_px])[0], scene_keypoints=kps,
                   radius_px=det.radius_px * c, work_scale=det.work_scale / c,
                   affine=tuple(tuple(v * c for v in row) for row in det.affine),
                   region_px=tuple(int(round(v * c)) for v in det.region_px))


def _for_display(scene_img, det, scene_points, image_scale: float = 1.0):
    """The scene, detection and points scaled so the image is at most FIGURE_MAX_PX wide or
    high (a 6000x4000 photo's figures would take seconds to encode), and that scale (figure
    px per frame px). image_scale is scene_img's px per frame px (a photo decoded reduced)."""
    g = min(1.0, FIGURE_MAX_PX / max(scene_img.shape[:2]))
    c = g * image_scale
    small = scene_img if g == 1.0 else cv2.resize(scene_img, None, fx=g, fy=g,
                                                  interpolation=cv2.INTER_AREA)
    pts = scene_points.copy()
    pts[:, :3] *= c
    return small, _scaled(det, c), pts, c


def _write_outputs(out_dir, reference, reference_img, scene_img, det, scene_points,
                   summary, image_scale: float = 1.0) -> None:
    """Every file of the sighting into a temporary folder that replaces ``out_dir`` whole."""
    scene_img, det, scene_points, g = _for_display(scene_img, det, scene_points, image_scale)
    summary["figure_scale"] = g  # figure px per scene px
    try:
        out_dir.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot write into {out_dir}: {exc.strerror or exc}") from None
    # The PNGs are encoded on worker threads while the next figure, the JSON and the
    # workbook are made; they are written when the writer's block ends, before the rename.
    with atomic_dir(out_dir) as tmp, PngWriter() as png:
        png.add(tmp / "scene.png", scene_img)
        own = reference.view_of == 0 if reference.view_of is not None else slice(None)
        what = f"reference points ({len(reference.scales)} scales"
        if len(reference.views) > 1:
            what += (f"; {len(reference.keypoints)} with the {len(reference.views) - 1} "
                     "synthesised views")
        view = None
        if det is not None and det.view > 0:  # the matches are on the view that verified
            vg, vm = reference.views[det.view]
            view = np.where(vm > 0, vg, 128).astype(np.uint8)
        drawing.draw_all(reference_img, scene_img, det, reference.keypoints[own], scene_points,
                         tmp, what + ")", summary["scene_keypoints_are"], view, png)
        (tmp / "detection.json").write_text(json.dumps(summary, indent=2) + "\n",
                                            encoding="utf-8")
        _write_xlsx(tmp / "Detection.xlsx", summary)
