"""The broader ball set (issue 19): balls of 15-150 px on grass, gravel, carpet and cluttered
photos; flat and 3-D shaded; partly occluded, motion-blurred, JPEG'd; plus ball-free frames
with look-alikes.

Shared by ``tests/test_vision_balls.py`` and ``benchmarks/bench_vision_balls.py``. Every frame
is drawn from one seed:

* **background** of a *kind*: ``grass`` (procedural grass or turf, ``tests/textures.py``, or
  scikit-image's CC0 grass photo tinted green), ``gravel``, ``carpet`` (procedural, or the
  CC0 gravel / brick photos) and ``clutter`` (the other photos of ``tests/data/photos``);
* **ball**, radius drawn evenly within one of the size bands ``BANDS_PX``: half the shipped
  flat reference (any in-plane rotation), half a **3-D shaded ball** rendered from the ball's
  mesh and texture (``scene.render_ball_sprite``) in a random orientation under a random
  directional light (a bank of ``N_SPRITES`` renders per set);
* **occlusion** of 30 % of the balls by a straight-edged occluder (a post, a foot) hiding 5-30
  % of the ball's area, filled with another patch of the background;
* **motion blur** of a walking camera on half the frames (a 2-9 px line kernel), then the
  camera effects of ``photo_scenes`` (lighting gradient, colour cast, noise, blur, JPEG).

``SOURCES`` splits every kind into a **tune** part (looked at while choosing settings) and a
**held-out** part (not tuned against). For photos the split is by photo; the procedural
textures of both parts come from the same generators with different seeds, and turf appears
in the held-out part only. Ball-free frames add look-alikes: a white disc with random dark
spots, a plain shaded sphere, a checkered disc, a honeycomb patch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import photo_scenes
import textures

BANDS_PX = ((15.0, 30.0), (30.0, 60.0), (60.0, 100.0), (100.0, 150.0))
N_SPRITES = 12
SOURCES = {
    "grass": {"tune": ("tex:grass", "photo:grass"), "held_out": ("tex:turf", "tex:grass")},
    "gravel": {"tune": ("tex:gravel",), "held_out": ("photo:gravel", "tex:gravel")},
    "carpet": {"tune": ("tex:carpet", "photo:brick"), "held_out": ("tex:carpet",)},
    "clutter": {"tune": ("photo:astronaut", "photo:coffee", "photo:camera", "photo:coins",
                         "photo:retina"),
                "held_out": ("photo:chelsea", "photo:rocket", "photo:hubble_deep_field",
                             "photo:immunohistochemistry", "photo:clock")},
}
KINDS = tuple(SOURCES)


@dataclass(frozen=True)
class BallScene:
    """One frame and its truth (centre and radius px; None without a ball)."""

    name: str
    kind: str
    bgr: np.ndarray
    centre_px: tuple[float, float] | None
    radius_px: float | None
    style: str  # "flat", "3d", or for a ball-free frame the look-alike ("none", ...)
    occluded: float  # fraction of the ball's area hidden
    blur_px: float


def sprite_bank(seed: int, n: int = N_SPRITES, side_px: int = 320) -> list[np.ndarray]:
    """n BGRA renders of the 3-D ball, random orientations and directional lights."""
    from biped_cli.config.vision import VisionConfig
    from biped_cli.sim import scene

    rng = np.random.default_rng(seed)
    cfg = VisionConfig()
    out = []
    with scene.SceneRenderer(cfg, scene.default_camera(cfg)) as r:
        for _ in range(n):
            q = rng.normal(size=4)
            d = rng.normal(size=3)
            d[1] = -abs(d[1]) - 0.3  # the light is on the camera's side of the ball
            light = (d.tolist(), rng.uniform(0.3, 0.6), rng.uniform(0.5, 0.9),
                     rng.uniform(0.0, 0.3))
            out.append(scene.render_ball_sprite(r, side_px, q / np.linalg.norm(q), light))
    return out


def _background(source: str, rng: np.random.Generator) -> np.ndarray:
    what, name = source.split(":")
    if what == "tex":
        return textures.texture(name, rng)
    frame = photo_scenes._crop(photo_scenes.photo(name), rng).astype(np.float32)
    if name == "grass":  # the CC0 photo is grey: grass is green
        frame = frame * np.array([rng.uniform(0.3, 0.6), 1.0, rng.uniform(0.4, 0.7)],
                                 np.float32)
    return frame


def _segment_offset(fraction: float) -> float:
    """Distance (in radii) from the centre of the chord that cuts off ``fraction`` of a disc."""
    lo, hi = -1.0, 1.0
    for _ in range(40):
        d = 0.5 * (lo + hi)
        seg = (math.acos(d) - d * math.sqrt(1 - d * d)) / math.pi
        lo, hi = (d, hi) if seg > fraction else (lo, d)
    return 0.5 * (lo + hi)


def _occlude(frame, cover, centre, radius, fraction, rng) -> np.ndarray:
    """Hide ``fraction`` of the ball behind a straight-edged occluder filled with ``cover``."""
    h, w = frame.shape[:2]
    a = rng.uniform(0, 2 * np.pi)
    n = np.array([math.cos(a), math.sin(a)])
    d = _segment_offset(fraction) * radius
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    s = (xx - centre[0]) * n[0] + (yy - centre[1]) * n[1]
    along = -(xx - centre[0]) * n[1] + (yy - centre[1]) * n[0]
    mask = (s > d) & (s < d + 2.5 * radius) & (np.abs(along) < 1.6 * radius)
    m = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), 0.7)[..., None]
    return frame * (1 - m) + cover * 0.8 * m


def _motion_blur(frame, rng):
    length = float(rng.uniform(2.0, 9.0))
    k = int(math.ceil(length)) | 1
    kernel = np.zeros((k, k), np.float32)
    a = rng.uniform(0, np.pi)
    c = (k - 1) / 2
    cv2.line(kernel, (int(round(c - length / 2 * math.cos(a))), int(round(c - length / 2 *
                                                                           math.sin(a)))),
             (int(round(c + length / 2 * math.cos(a))), int(round(c + length / 2 *
                                                                  math.sin(a)))), 1.0, 1,
             cv2.LINE_AA)
    return cv2.filter2D(frame, -1, kernel / kernel.sum()), length


def make_ball_scene(kind: str, source: str, band: int, sprites, flat_bgra,
                    rng: np.random.Generator, index: int = 0) -> BallScene:
    """One frame of the kind with a ball in size band ``band``."""
    frame = _background(source, rng)
    lo, hi = BANDS_PX[band]
    radius = float(rng.uniform(lo, hi))
    w, h = textures.SIZE
    centre = (float(rng.uniform(radius, w - radius)), float(rng.uniform(radius, h - radius)))
    style = "3d" if rng.random() < 0.5 else "flat"
    ball = sprites[int(rng.integers(len(sprites)))] if style == "3d" else flat_bgra
    frame = photo_scenes._paste_ball(frame, ball, centre, radius, float(rng.uniform(0, 360)))
    occluded = 0.0
    if rng.random() < 0.3:
        occluded = float(rng.uniform(0.05, 0.3))
        cover = np.roll(_background(source, rng), (h // 3, w // 3), axis=(0, 1))
        frame = _occlude(frame, cover, centre, radius, occluded, rng)
    blur = 0.0
    if rng.random() < 0.5:
        frame, blur = _motion_blur(frame, rng)
    return BallScene(f"{kind}-{source}-{style}-r{radius:.0f}-{index}", kind,
                     photo_scenes._camera(frame, rng), centre, radius, style, occluded, blur)


def _lookalike(frame, rng) -> tuple[np.ndarray, str]:
    """A round or patterned thing that is not a soccer ball."""
    h, w = frame.shape[:2]
    r = float(rng.uniform(20, 110))
    c = (float(rng.uniform(r, w - r)), float(rng.uniform(r, h - r)))
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    dx, dy = (xx - c[0]) / r, (yy - c[1]) / r
    inside = dx * dx + dy * dy < 1
    shade = np.clip(1.0 - 0.35 * (dx + dy) / 1.4, 0.4, 1.1)  # lit from the top left
    kind = ("spots", "sphere", "checker", "honeycomb")[int(rng.integers(4))]
    if kind == "spots":
        v = np.full((h, w), 230, np.float32)
        for _ in range(int(rng.integers(6, 15))):
            px, py, pr = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.08, 0.25)
            v[(dx - px) ** 2 + (dy - py) ** 2 < pr * pr] = 25
    elif kind == "sphere":
        v = np.full((h, w), rng.uniform(150, 240), np.float32)
    elif kind == "checker":
        n = rng.uniform(3, 7)
        v = np.where((np.floor(dx * n) + np.floor(dy * n)) % 2 == 0, 230, 25).astype(np.float32)
    else:
        s = rng.uniform(0.15, 0.35)
        q = np.abs(((dx / s) % 2) - 1) + np.abs(((dy / s + (dx / s // 2) % 2) % 2) - 1)
        v = np.where(q > 1.2, 25, 230).astype(np.float32)
        inside = (np.abs(dx) < 1) & (np.abs(dy) < 0.8)
    m = cv2.GaussianBlur(inside.astype(np.float32), (0, 0), 0.8)[..., None]
    return frame * (1 - m) + (v * shade)[..., None] * m, kind


def make_empty_scene(kind: str, source: str, rng: np.random.Generator,
                     index: int = 0) -> BallScene:
    """A ball-free frame of the kind; half of them hold a look-alike."""
    frame, style = _background(source, rng), "none"
    if rng.random() < 0.5:
        frame, style = _lookalike(frame, rng)
    if rng.random() < 0.5:
        frame, _ = _motion_blur(frame, rng)
    return BallScene(f"{kind}-{source}-empty-{style}-{index}", kind,
                     photo_scenes._camera(frame, rng), None, None, style, 0.0, 0.0)


def ball_set(part: str, per_cell: int, seed: int, flat_bgra: np.ndarray):
    """per_cell balls for every (kind, size band) of the part, cycling through its sources."""
    rng = np.random.default_rng(seed)
    sprites = sprite_bank(seed)
    out = []
    for kind in KINDS:
        srcs = SOURCES[kind][part]
        for band in range(len(BANDS_PX)):
            for i in range(per_cell):
                out.append(make_ball_scene(kind, srcs[i % len(srcs)], band, sprites, flat_bgra,
                                           rng, len(out)))
    return out


def empty_set(part: str, per_kind: int, seed: int) -> list[BallScene]:
    """per_kind ball-free frames for every kind of the part."""
    rng = np.random.default_rng(seed + 1)
    return [make_empty_scene(kind, SOURCES[kind][part][i % len(SOURCES[kind][part])], rng, i)
            for kind in KINDS for i in range(per_kind)]


def band_of(radius_px: float) -> int:
    """Index of the size band a radius falls in."""
    return next(i for i, (lo, hi) in enumerate(BANDS_PX) if radius_px < hi or i == 3)
