"""Ground truth for detection: scene grids to render and the errors of one detection.

Shared by ``tests/test_vision.py`` and ``benchmarks/bench_vision.py`` so that the figures in
``docs/vision.md`` and the pass/fail checks use one definition of "found" and of "error".
The truth comes from the renderer: the ball's segmentation mask (pixel centre and radius) and
the position the ball was placed at (world).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.sim import scene
from biped_cli.vision import localization


@dataclass(frozen=True)
class Score:
    """How one detection compares with the rendered truth."""

    found: bool
    centre_error_radii: float | None  # pixel distance / the mask's equivalent radius
    world_error_m: float | None  # depth-buffer localization vs the placed position
    plane_error_m: float | None  # ground-plane localization vs the placed position
    distance_m: float  # true ground distance robot -> ball


def ball_grid(distances_m=(0.5, 0.9, 1.3, 1.7, 2.1, 2.5),
              bearings_deg=(-24.0, -12.0, 0.0, 12.0, 24.0)) -> list[tuple[tuple[float, float],
                                                                         float]]:
    """(ball_xy, rotation_deg) over distances x bearings, rotations spread evenly on 0-180."""
    pairs = [(d, b) for d in distances_m for b in bearings_deg]
    n, cases = len(pairs), []
    step = next(k for k in (7, 11, 13, 17, 1) if math.gcd(k, n) == 1)
    for i, (d, b) in enumerate(pairs):
        # A permutation of n evenly spaced angles 0..180, so rotation is not tied to distance.
        rot = 180.0 * ((i * step) % n) / max(n - 1, 1)
        cases.append(((d * math.cos(math.radians(b)), d * math.sin(math.radians(b))), rot))
    return cases


def random_balls(cfg: VisionConfig, n: int, seed: int) -> list[tuple[tuple[float, float], float]]:
    """n random in-view (ball_xy, rotation_deg): distance 0.5-2.5 m, any bearing in view."""
    rng = np.random.default_rng(seed)
    cam = scene.default_camera(cfg)
    view, proj = scene.camera_matrices(cfg, cam)
    out = []
    while len(out) < n:
        d, b = rng.uniform(0.5, 2.5), rng.uniform(-35.0, 35.0)
        xy = (d * math.cos(math.radians(b)), d * math.sin(math.radians(b)))
        px = localization.project((*xy, cfg.ball_radius_m), view, proj, cfg.image_width,
                           cfg.image_height)
        margin = 0.5 * cfg.ball_radius_m / d * cfg.image_height  # keep most of the ball in view
        if px and margin < px[0] < cfg.image_width - margin and px[1] < cfg.image_height:
            out.append((xy, float(rng.uniform(0.0, 180.0))))
    return out


def no_ball_views(cfg: VisionConfig, n: int = 10) -> list[dict]:
    """Keyword arguments of SceneRenderer.render for n ball-free views, half with distractors."""
    views = []
    for k in range(n):
        yaw, p = math.radians(36.0 * k), math.radians(cfg.camera_pitch_deg)
        eye = (0.3 * k - 1.0, 0.2 * k, cfg.camera_height_m)
        fwd = (math.cos(p) * math.cos(yaw), math.cos(p) * math.sin(yaw), -math.sin(p))
        up = (math.sin(p) * math.cos(yaw), math.sin(p) * math.sin(yaw), math.cos(p))
        views.append(dict(eye=eye, target=tuple(np.add(eye, fwd)), up=up,
                          distractors=k % 2 == 1))
    return views


def true_centre_px(shot: scene.RenderedScene, cfg: VisionConfig) -> tuple[float, float, float]:
    """The ball's pixel centre and radius from its segmentation mask.

    Centre: the mask's centroid, except for a ball cut by the image border, whose visible
    part's centroid is not its centre: there the projection of the ball's centre is used.
    Radius: that of the disc with the mask's area (the unclipped area when clipped).
    """
    m = shot.ball_mask
    vs, us = np.nonzero(m)
    h, w = m.shape
    if not (m[0].any() or m[-1].any() or m[:, 0].any() or m[:, -1].any()):
        return float(us.mean()), float(vs.mean()), math.sqrt(len(us) / math.pi)
    u, v = localization.project((*shot.ball_xy, cfg.ball_radius_m), shot.view,
                                shot.projection, w, h)
    # Radius of a clipped ball: the largest distance from the centre to a visible ball pixel
    # that is not on the border (the outline), a slight underestimate at worst.
    inner = (us > 0) & (us < w - 1) & (vs > 0) & (vs < h - 1)
    return float(u), float(v), float(np.hypot(us[inner] - u, vs[inner] - v).max())


def score(det, shot: scene.RenderedScene, cfg: VisionConfig) -> Score:
    """Compare a Detection (or None) with the rendered truth of its scene."""
    gu, gv, radius = true_centre_px(shot, cfg)
    dist = localization.distance_from_robot(shot.ball_xy)
    if det is None:
        return Score(False, None, None, None, dist)
    u, v = det.centre_px
    h, w_px = shot.depth.shape
    args = (det.centre_px, det.radius_px, shot.view, shot.projection, w_px, h,
            cfg.ball_radius_m)
    w = localization.localize_ball(*args, shot.depth)
    g = localization.localize_ball(*args)
    err = lambda p: None if p is None else math.hypot(p[0] - shot.ball_xy[0],  # noqa: E731
                                                      p[1] - shot.ball_xy[1])
    return Score(True, math.hypot(u - gu, v - gv) / radius, err(w), err(g), dist)
