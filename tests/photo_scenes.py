"""A real-photo test set: the shipped ball reference composited into real photographs.

Shared by ``tests/test_vision_photos.py`` and ``benchmarks/bench_vision.py``. The backgrounds
are sample photographs from scikit-image (``tests/data/photos/README.md`` names each source and
licence). Every scene is drawn from one seed: a random 640x480 crop of a photo (scaled), and,
for a ball scene, the ball at radius 25-90 px in any in-plane rotation (for a quarter of
the balls cut by the frame edge: the centre up to 0.3 radii outside the frame, so up to about
70 % of the ball is hidden), then camera effects over the whole frame: a lighting gradient, a
colour cast, sensor noise, blur (sigma <= 1.2) and JPEG (quality 55-80).

The photos are split in two: TUNE (looked at while choosing settings) and HELD_OUT (a check
never tuned against). Both parts are reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

PHOTO_DIR = Path(__file__).resolve().parent / "data" / "photos"
TUNE = ("astronaut", "coffee", "grass", "brick", "camera", "coins", "retina")
HELD_OUT = ("chelsea", "rocket", "gravel", "hubble_deep_field", "immunohistochemistry")
FRAME = (640, 480)  # width, height


@dataclass(frozen=True)
class PhotoScene:
    """One composited frame and its truth (centre and radius in px; None without a ball)."""

    name: str
    bgr: np.ndarray
    centre_px: tuple[float, float] | None
    radius_px: float | None


def photo(name: str) -> np.ndarray:
    """A background photo as BGR."""
    image = cv2.imread(str(PHOTO_DIR / f"{name}.jpg"), cv2.IMREAD_COLOR)
    if image is None:
        raise FileNotFoundError(PHOTO_DIR / f"{name}.jpg")
    return image


def _crop(image: np.ndarray, rng: np.random.Generator, size=FRAME) -> np.ndarray:
    """A random crop of the photo with the frame's aspect ratio, scaled to the frame size."""
    h, w = image.shape[:2]
    aspect = size[0] / size[1]
    cw = rng.uniform(0.6, 1.0) * min(w, h * aspect)
    ch = cw / aspect
    x0, y0 = rng.uniform(0, w - cw), rng.uniform(0, h - ch)
    m = np.array([[size[0] / cw, 0, -x0 * size[0] / cw], [0, size[1] / ch, -y0 * size[1] / ch]])
    return cv2.warpAffine(image, m, size, flags=cv2.INTER_AREA if cw > size[0] else
                          cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)


def _paste_ball(frame: np.ndarray, ball_bgra: np.ndarray, centre, radius: float,
                angle_deg: float) -> np.ndarray:
    """The ball (BGRA reference, alpha = ball) scaled to radius px, rotated, alpha-blended."""
    h, w = ball_bgra.shape[:2]
    alpha = ball_bgra[..., 3] > 127
    ref_r = math.sqrt(alpha.sum() / math.pi)
    s = radius / ref_r
    m = cv2.getRotationMatrix2D(((w - 1) / 2.0, (h - 1) / 2.0), angle_deg, s)
    m[:, 2] += np.subtract(centre, ((w - 1) / 2.0, (h - 1) / 2.0))
    size = (frame.shape[1], frame.shape[0])
    # Supersampled alpha: the ball's edge is anti-aliased as a camera would record it.
    ball = cv2.warpAffine(ball_bgra[..., :3], m, size, flags=cv2.INTER_AREA if s < 1 else
                          cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    a = cv2.warpAffine(ball_bgra[..., 3].astype(np.float32) / 255.0, m, size,
                       flags=cv2.INTER_LINEAR)[..., None]
    return (frame * (1 - a) + ball * a).astype(np.float32)


def _camera(frame: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Lighting gradient, colour cast, noise, blur and JPEG, as a cheap camera would add."""
    h, w = frame.shape[:2]
    theta = rng.uniform(0, 2 * np.pi)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    ramp = ((xx - w / 2) * np.cos(theta) + (yy - h / 2) * np.sin(theta)) / max(w, h)
    light = rng.uniform(0.75, 1.1) * (1 + rng.uniform(0.2, 0.6) * ramp)
    cast = rng.uniform(0.85, 1.15, 3).astype(np.float32)
    out = frame * light[..., None] * cast + rng.normal(0, rng.uniform(1.0, 5.0), frame.shape)
    sigma = rng.uniform(0.0, 1.2)
    out = np.clip(out, 0, 255).astype(np.uint8)
    if sigma > 0.3:
        out = cv2.GaussianBlur(out, (0, 0), sigma)
    quality = int(rng.integers(55, 81))
    return cv2.imdecode(cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, quality])[1],
                        cv2.IMREAD_COLOR)


def make_scene(name: str, ball_bgra: np.ndarray | None, rng: np.random.Generator,
               index: int = 0) -> PhotoScene:
    """One frame of the photo name, with the ball (when ball_bgra is given) or without."""
    frame = _crop(photo(name), rng).astype(np.float32)
    centre = radius = None
    if ball_bgra is not None:
        radius = float(rng.uniform(25.0, 90.0))
        # A quarter cut by the frame edge (centre up to 0.3 radii outside), else fully inside.
        lo = -0.3 * radius if rng.random() < 0.25 else radius
        centre = (float(rng.uniform(lo, FRAME[0] - lo)), float(rng.uniform(lo, FRAME[1] - lo)))
        frame = _paste_ball(frame, ball_bgra, centre, radius, float(rng.uniform(0, 360)))
    tag = "ball" if ball_bgra is not None else "empty"
    return PhotoScene(f"{name}-{tag}-{index}", _camera(frame, rng), centre, radius)


def photo_set(names, ball_bgra: np.ndarray, n_ball: int, n_empty: int,
              seed: int) -> tuple[list[PhotoScene], list[PhotoScene]]:
    """n_ball ball scenes and n_empty ball-free scenes, cycling through the photos names."""
    rng = np.random.default_rng(seed)
    balls = [make_scene(names[i % len(names)], ball_bgra, rng, i) for i in range(n_ball)]
    empty = [make_scene(names[i % len(names)], None, rng, i) for i in range(n_empty)]
    return balls, empty


def centre_error_radii(det, scene: PhotoScene) -> float | None:
    """Distance of a detection's centre from the truth, in true ball radii (None if no det)."""
    if det is None:
        return None
    return math.hypot(det.centre_px[0] - scene.centre_px[0],
                      det.centre_px[1] - scene.centre_px[1]) / scene.radius_px
