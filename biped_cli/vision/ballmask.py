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

from biped_cli.vision.silhouette import off_axis, refine_centre

_WORK_RADIUS_PX = 24.0  # the crop is scaled so the ball's radius is this many px
_INNER = 0.45  # ball sample: within this many radii of the (possibly off) centre
_RING = (1.7, 2.4)  # ground sample: this ring, in radii
_BINS = (10, 12, 12)  # Lab histogram bins (L, a, b)
_MIN_DISC = 0.2  # least disc score (mean probability inside minus outside) to trust it


# The pixels cv2.circle fills for a radius-2 dot about (0, 0), as (dy, dx): the matched points'
# dots are stamped with it (as drawing each with cv2.circle does, without a call per point).
_DOT = np.argwhere(cv2.circle(np.zeros((5, 5), np.uint8), (2, 2), 2, 1, -1)) - 2


def _histogram(lab: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Normalised, smoothed Lab histogram of the masked pixels."""
    h = cv2.calcHist([lab], [0, 1, 2], mask, list(_BINS), [0, 256, 0, 256, 0, 256])
    h = h.reshape(_BINS).astype(np.float32)
    for axis in range(3):  # a [1, 2, 1] blur along each axis: neighbouring colours agree
        h = 0.25 * np.roll(h, 1, axis) + 0.5 * h + 0.25 * np.roll(h, -1, axis)
    return h / max(float(h.sum()), 1e-9)


def _dots(shape, pts) -> np.ndarray:
    """A bool mask of shape with a radius-2 dot (cv2.circle's, filled) at each point, rounded
    to the nearest pixel; the dots are cut at the mask's edges."""
    uv = np.round(np.asarray(pts, np.float64).reshape(-1, 2)).astype(np.int64)
    ys, xs = uv[:, 1, None] + _DOT[None, :, 0], uv[:, 0, None] + _DOT[None, :, 1]
    ok = (ys >= 0) & (ys < shape[0]) & (xs >= 0) & (xs < shape[1])
    near = np.zeros(shape, bool)
    near[ys[ok], xs[ok]] = True
    return near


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
    c = ((centre_px[0] - x0) * s, (centre_px[1] - y0) * s)
    d = np.hypot(np.arange(cw, dtype=np.float32)[None] - c[0],
                 np.arange(ch, dtype=np.float32)[:, None] - c[1]) / _WORK_RADIUS_PX
    ball = d < _INNER
    if inside_px is not None and len(inside_px):
        ball |= _dots((ch, cw), (np.asarray(inside_px, np.float64) - (x0, y0)) * s)
    ground = (d > _RING[0]) & (d < _RING[1]) & ~ball
    if ball.sum() < 20 or ground.sum() < 20:
        return None
    hb = _histogram(lab, ball.astype(np.uint8))
    hg = _histogram(lab, ground.astype(np.uint8))
    idx = tuple((lab[..., i].astype(np.int32) * n) // 256 for i, n in enumerate(_BINS))
    flat = (idx[0] * _BINS[1] + idx[1]) * _BINS[2] + idx[2]  # each pixel's bin, as one index
    pb, pg = hb.ravel()[flat], hg.ravel()[flat]
    prob = pb / np.maximum(pb + pg, 1e-9)
    prob[(pb + pg) < 1e-7] = 0.5  # a colour seen in neither sample says nothing
    return (255.0 * prob).astype(np.float32), s, (x0, y0)


def fit_disc(prob: np.ndarray, centre, radius: float, search: float, radius_range,
             inside=None, ring: float = 1.35):
    """The disc (centre, radius, score) on a ball-probability map that best holds the ball:
    mean probability inside it minus that in the ring just outside (out to ``ring`` radii),
    over centres within ``search`` radii and radii within ``radius_range`` (multiples of
    radius), all in the map's pixels; None when no disc holds the matched points ``inside``.

    A region score, not an edge score: on gravel or carpet the map is speckled, and an edge
    search follows the speckle, while the mean over a disc averages it away."""
    h, w = prob.shape
    p = prob.astype(np.float32) / 255.0
    best = None
    step = max(1.0, 0.06 * radius)
    offs = np.arange(-search * radius, search * radius + 1e-9, step)
    gx, gy = np.meshgrid(centre[0] + offs, centre[1] + offs)
    cx, cy = gx.ravel(), gy.ravel()
    ok = (cx >= 0) & (cx < w) & (cy >= 0) & (cy < h)
    cx, cy = cx[ok], cy[ok]
    # A centre within half a pixel of the far edge rounds onto it: clip, or it indexes past.
    ix = np.minimum(np.round(cx), w - 1).astype(int)
    iy = np.minimum(np.round(cy), h - 1).astype(int)
    for rr in np.geomspace(radius_range[0], radius_range[1], 9) * radius:
        k_in, k_ring = _disc_kernels(rr, ring)
        s_in = cv2.filter2D(p, -1, k_in, borderType=cv2.BORDER_CONSTANT)
        n_in = cv2.filter2D(np.ones_like(p), -1, k_in, borderType=cv2.BORDER_CONSTANT)
        s_out = cv2.filter2D(p, -1, k_ring, borderType=cv2.BORDER_CONSTANT)
        n_out = cv2.filter2D(np.ones_like(p), -1, k_ring, borderType=cv2.BORDER_CONSTANT)
        score = s_in / np.maximum(n_in, 1e-6) - s_out / np.maximum(n_out, 1e-6)
        score[(n_in < 0.5 * k_in.sum()) | (n_out < 0.3 * k_ring.sum())] = -np.inf
        sc = score[iy, ix]
        if inside is not None and len(inside):
            reach = np.hypot(cx[:, None] - inside[None, :, 0], cy[:, None] - inside[None, :, 1])
            sc = np.where(reach.max(axis=1) <= rr + 1.5, sc, -np.inf)
        i = int(np.argmax(sc))
        if np.isfinite(sc[i]) and (best is None or sc[i] > best[2]):
            best = ((float(cx[i]), float(cy[i])), float(rr), float(sc[i]))
    return best


def _disc_kernels(r: float, ring: float):
    """A disc of radius r and the ring from r to ring * r, as 0/1 float kernels."""
    n = int(np.ceil(ring * r)) + 1
    yy, xx = np.mgrid[-n:n + 1, -n:n + 1].astype(np.float32)
    d = np.hypot(xx, yy)
    return (d <= r).astype(np.float32), ((d > r) & (d <= ring * r)).astype(np.float32)


def work_map(frame_bgr: np.ndarray, f: float, centre_px, radius_px: float, inside_px=None):
    """``ball_probability`` about a fit given in work pixels (f: work px per frame px)."""
    return ball_probability(frame_bgr, np.divide(centre_px, f), radius_px / f,
                            None if inside_px is None else np.asarray(inside_px) / f)


def mapped(frame_bgr: np.ndarray, f: float, centre_px, radius_px: float, inside_px=None,
           got=None):
    """``work_map`` (or the caller's ``got`` of it) with the map's origin and the work px →
    map px conversion: (prob, map px per frame px, origin, to_map), or None where the map
    cannot be learnt."""
    if got is None:
        got = work_map(frame_bgr, f, centre_px, radius_px, inside_px)
    if got is None or got is False:
        return None
    prob, s, (x0, y0) = got
    return prob, s, (x0, y0), lambda p: (np.asarray(p, np.float64) / f - (x0, y0)) * s


def refine_on_colour(frame_bgr: np.ndarray, f: float, centre_px, radius_px: float,
                     search: float, radius_range, inside_px=None, disc_fallback: bool = False,
                     got=None, focal_px: float | None = None):
    """Centre and radius (work px) of the outline on the ball-probability map, or None.

    The outline is searched on the map's edges; with ``disc_fallback``, when no edge outline
    stands out, the disc holding the most ball-like pixels (``fit_disc``) is taken, refined
    by a narrow edge search from it.

    frame_bgr is the frame at its own size and f the work pixels per frame pixel; centre_px,
    radius_px and inside_px (the matched points) are in work pixels, as is the answer. got:
    ``work_map`` of these, when the caller has it already. With focal_px (work px) the
    outline is the ellipse a sphere makes off the optical axis (a ball near the frame's
    corner is elongated by up to ~1.2 at a 60° field of view), else a circle.
    """
    got = mapped(frame_bgr, f, centre_px, radius_px, inside_px, got)
    if got is None:
        return None
    prob, s, (x0, y0), to_crop = got
    inside = None if inside_px is None else to_crop(inside_px)
    c0, r0 = to_crop(centre_px), radius_px / f * s
    # the map is a scaled crop: the ellipse's shape comes from the work frame's geometry
    outline = None if not focal_px else off_axis(
        centre_px, (frame_bgr.shape[0] * f, frame_bgr.shape[1] * f), focal_px)
    refined = refine_centre(prob, c0, r0, search, None, radius_range=radius_range,
                            inside_px=inside, outline=outline)
    if refined is None and disc_fallback:
        disc = fit_disc(prob, c0, r0, search, radius_range, inside)
        if disc is not None and disc[2] >= _MIN_DISC:  # the edge search, narrowed, from it
            refined = refine_centre(prob, disc[0], disc[1], 0.25, None,
                                    radius_range=(0.9, 1.1), inside_px=inside,
                                    min_contrast=1.0, outline=outline) or disc[:2]
    if refined is None:
        return None
    (u, v), r = refined
    return ((u / s + x0) * f, (v / s + y0) * f), r / s * f
