"""Which pixels near a verified detection are the ball: a colour model learnt on the spot.

Feature matching says *that* the ball is there and about how big it is; when the ball shows
another side than the reference (a 3-D ball in any orientation), the matched panels are
off-centre and so is the mapped centre, by up to about half a radius. The ball's outline
fixes the centre, but on grass, gravel or carpet the grey-level edges of the ground are as
strong as the ball's rim, so an edge search on the grey frame is pulled off or gives up.

Here the ball is told from its own surroundings by colour instead. Around the detection
(centre c, radius r): the pixels within ``_INNER`` r of c and around the matched points are
surely ball even when c is half a radius off; the ring from ``_RING[0]`` to ``_RING[1]`` r is
surely ground. Their Lab histograms (smoothed) give, for every pixel, the probability that it
is ball (histogram back-projection, equal priors). On that map the ground is flat and the
ball's rim is the one strong round edge, which ``silhouette.refine_centre`` then fits. The
model adapts to each frame: white and black panels against green grass, against grey gravel
(the panels are whiter and blacker than the stones), against a cluttered photo.
"""

from __future__ import annotations

import cv2
import numpy as np

from biped_cli.vision.silhouette import refine_centre

_WORK_RADIUS_PX = 24.0  # the crop is scaled so the ball's radius is this many px
_INNER = 0.45  # ball sample: within this many radii of the (possibly off) centre
_RING = (1.7, 2.4)  # ground sample: this ring, in radii
_BINS = (10, 12, 12)  # Lab histogram bins (L, a, b)


def _histogram(lab: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Normalised, smoothed Lab histogram of the masked pixels."""
    h = cv2.calcHist([lab], [0, 1, 2], mask, list(_BINS), [0, 256, 0, 256, 0, 256])
    h = h.reshape(_BINS).astype(np.float32)
    for axis in range(3):  # a [1, 2, 1] blur along each axis: neighbouring colours agree
        h = 0.25 * np.roll(h, 1, axis) + 0.5 * h + 0.25 * np.roll(h, -1, axis)
    return h / max(float(h.sum()), 1e-9)


def ball_probability(frame_bgr: np.ndarray, centre_px, radius_px: float, inside_px=None):
    """The ball-probability map of a crop around a detection, and where the crop is.

    Returns (prob, scale, (x0, y0)): prob is float32 in [0, 255] over the crop
    frame[y0:y1, x0:x1] scaled by ``scale``; None when the crop is too small or either sample
    is empty (the ball at the frame's edge with no ground around it, say).
    """
    h, w = frame_bgr.shape[:2]
    half = _RING[1] * radius_px + 2
    x0, y0 = int(max(0, centre_px[0] - half)), int(max(0, centre_px[1] - half))
    x1, y1 = int(min(w, centre_px[0] + half + 1)), int(min(h, centre_px[1] + half + 1))
    if x1 - x0 < 8 or y1 - y0 < 8:
        return None
    s = _WORK_RADIUS_PX / max(radius_px, 1.0)
    crop = cv2.resize(np.ascontiguousarray(frame_bgr[y0:y1, x0:x1, :3]), None, fx=s, fy=s,
                      interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
    lab = cv2.cvtColor(cv2.GaussianBlur(crop, (0, 0), 1.0), cv2.COLOR_BGR2Lab)
    ch, cw = lab.shape[:2]
    yy, xx = np.mgrid[0:ch, 0:cw].astype(np.float32)
    c = ((centre_px[0] - x0) * s, (centre_px[1] - y0) * s)
    d = np.hypot(xx - c[0], yy - c[1]) / _WORK_RADIUS_PX
    ball = d < _INNER
    if inside_px is not None and len(inside_px):
        pts = (np.asarray(inside_px, np.float64) - (x0, y0)) * s
        near = np.zeros((ch, cw), np.uint8)
        for u, v in pts:
            cv2.circle(near, (int(round(u)), int(round(v))), 2, 1, -1)
        ball |= near > 0
    ground = (d > _RING[0]) & (d < _RING[1]) & ~ball
    if ball.sum() < 20 or ground.sum() < 20:
        return None
    hb = _histogram(lab, ball.astype(np.uint8))
    hg = _histogram(lab, ground.astype(np.uint8))
    idx = tuple((lab[..., i].astype(np.int32) * n) // 256 for i, n in enumerate(_BINS))
    pb, pg = hb[idx], hg[idx]
    prob = pb / np.maximum(pb + pg, 1e-9)
    prob[(pb + pg) < 1e-7] = 0.5  # a colour seen in neither sample says nothing
    return (255.0 * prob).astype(np.float32), s, (x0, y0)


def refine_on_colour(frame_bgr: np.ndarray, f: float, centre_px, radius_px: float,
                     search: float, radius_range, inside_px=None):
    """Centre and radius (work px) of the outline on the ball-probability map, or None.

    frame_bgr is the frame at its own size and f the work pixels per frame pixel; centre_px,
    radius_px and inside_px (the matched points) are in work pixels, as is the answer.
    """
    got = ball_probability(frame_bgr, np.divide(centre_px, f), radius_px / f,
                           None if inside_px is None else np.asarray(inside_px) / f)
    if got is None:
        return None
    prob, s, (x0, y0) = got
    to_crop = lambda p: (np.asarray(p, np.float64) / f - (x0, y0)) * s  # noqa: E731
    refined = refine_centre(prob, to_crop(centre_px), radius_px / f * s, search, None,
                            radius_range=radius_range,
                            inside_px=None if inside_px is None else to_crop(inside_px))
    if refined is None:
        return None
    (u, v), r = refined
    return ((u / s + x0) * f, (v / s + y0) * f), r / s * f
