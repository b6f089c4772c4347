"""Fine-texture backgrounds drawn from a seed: grass, artificial turf, gravel, carpet.

The ball on grass is the thesis's scene (a soccer ball on a field), and fine texture is what
starves a feature detector: its strongest points land on blades and stones everywhere. These
generators make such ground at 640x480 from one seed (no files, no licences): each is a few
thousand strokes or stones at the scale of a few pixels, under a lighting gradient, so that
every crop differs. ``texture(kind, rng)`` is the entry point; ``KINDS`` lists them.
"""

from __future__ import annotations

import cv2
import numpy as np

KINDS = ("grass", "turf", "gravel", "carpet")
SIZE = (640, 480)  # width, height


def _grass(rng: np.random.Generator, turf: bool) -> np.ndarray:
    """Blades: short thin strokes, mostly upright, in shades of green, over dark soil."""
    w, h = SIZE
    base = np.array([30, 70, 40] if not turf else [40, 120, 40], np.float32)  # BGR
    img = np.empty((h, w, 3), np.float32)
    img[:] = base * rng.uniform(0.7, 1.2)
    n = int(rng.uniform(9000, 16000))
    xs, ys = rng.uniform(0, w, n), rng.uniform(0, h, n)
    spread = 0.25 if turf else 0.6
    ang = np.pi / 2 + rng.normal(0, spread, n)
    length = rng.uniform(4, 11 if not turf else 7, n)
    shade = rng.uniform(0.6, 1.6, n)
    hue = rng.normal(0, 12, (n, 3))
    green = np.array([40, 150, 70] if not turf else [50, 170, 60], np.float32)
    for x, y, a, ln, s, dh in zip(xs, ys, ang, length, shade, hue, strict=True):
        col = tuple(float(c) for c in np.clip(green * s + dh, 0, 255))
        cv2.line(img, (int(x), int(y)), (int(x + ln * np.cos(a)), int(y - ln * np.sin(a))),
                 col, 1, cv2.LINE_AA)
    return img


def _gravel(rng: np.random.Generator) -> np.ndarray:
    """Stones: overlapping shaded ellipses of 2-9 px in greys and browns."""
    w, h = SIZE
    img = np.full((h, w, 3), rng.uniform(60, 110), np.float32)
    n = int(rng.uniform(5000, 8000))
    tint = rng.uniform(0.85, 1.15, 3)
    for _ in range(n):
        x, y = rng.uniform(0, w), rng.uniform(0, h)
        a, b = rng.uniform(2, 9), rng.uniform(2, 7)
        g = rng.uniform(70, 210)
        cv2.ellipse(img, (int(x), int(y)), (int(a), int(b)), float(rng.uniform(0, 180)), 0,
                    360, tuple(float(c) for c in g * tint * rng.uniform(0.9, 1.1, 3)), -1,
                    cv2.LINE_AA)
        # a highlight on the lit side and a shadow on the other: stones have relief
        cv2.ellipse(img, (int(x - a / 3), int(y - b / 3)), (max(1, int(a / 3)),
                                                             max(1, int(b / 3))), 0, 0, 360,
                    tuple(float(min(255, g * 1.25)) for _ in range(3)), -1, cv2.LINE_AA)
    return img


def _carpet(rng: np.random.Generator) -> np.ndarray:
    """Loops: band-passed noise at 2-4 px with a woven grid, in one random colour."""
    w, h = SIZE
    noise = rng.normal(0, 1, (h, w)).astype(np.float32)
    fine = cv2.GaussianBlur(noise, (0, 0), 0.8) - cv2.GaussianBlur(noise, (0, 0), 2.5)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    period = rng.uniform(3.0, 6.0)
    weave = np.sin(2 * np.pi * xx / period) * np.sin(2 * np.pi * yy / period)
    v = 0.6 * fine / fine.std() + 0.4 * weave
    colour = rng.uniform(40, 200, 3).astype(np.float32)
    return np.clip(colour * (1 + 0.35 * v[..., None]), 0, 255)


def texture(kind: str, rng: np.random.Generator) -> np.ndarray:
    """A 640x480 BGR (float32, 0-255) ground of the kind, drawn from rng."""
    if kind == "gravel":
        img = _gravel(rng)
    elif kind == "carpet":
        img = _carpet(rng)
    elif kind in ("grass", "turf"):
        img = _grass(rng, kind == "turf")
    else:
        raise ValueError(f"unknown texture {kind!r}; use one of {', '.join(KINDS)}")
    w, h = SIZE
    yy = np.linspace(-0.5, 0.5, h, dtype=np.float32)[:, None, None]
    img = img * (1 + rng.uniform(-0.3, 0.3) * yy)  # farther ground is lit differently
    return cv2.GaussianBlur(np.clip(img, 0, 255), (0, 0), 0.5)
