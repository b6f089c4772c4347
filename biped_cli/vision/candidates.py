"""Where in a frame the ball may be: candidates from match votes and from contrast blobs.

Votes: every putative match of a whole-frame keypoint to a reference keypoint says where the
ball's centre is and how big the ball is (the keypoints' position, size and angle fix a
similarity), so matches on the ball agree and chance matches on clutter scatter. Votes are
counted per scene point over position and log-size, and the peaks, strongest first, are the
candidates. This ranks places by how ball-like they look (the matches themselves) rather than
by contrast, so faces, flags and texture in a photo do not crowd the ball out.

Contrast blobs: compact high-contrast blobs (a black-and-white ball on plainer ground). They
serve detectors whose whole-frame features miss small balls (SIFT on far rendered balls).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.vision.reference import Reference

_SIZE_BIN = np.log(1.5)  # log-radius bin width: radii within a factor 1.5 share a bin
_CELL_PX = 8.0  # position grid of the vote (work-frame px)
_PEAK_MIN_R = 6.0  # smallest radius (half-size px) the contrast peaks look for
_PEAK_STRIDE = 2  # the contrast peaks are scored on every other half-size pixel
_MARGIN_CELLS = 8  # the grid reaches this far past the frame: a cut ball's centre may be out


@dataclass(frozen=True)
class Candidate:
    """A place the ball may be: centre and radius (px), the votes for it, their matches."""

    centre_px: tuple[float, float]
    radius_px: float
    votes: int
    pairs: np.ndarray  # (K, 2) putative matches that voted here

    @property
    def box(self) -> tuple[int, int, int, int]:
        """The square region (x, y, w, h) around the candidate, 1.3 radii of margin."""
        side = int(2.6 * self.radius_px) + 4
        return (int(self.centre_px[0] - side / 2), int(self.centre_px[1] - side / 2), side, side)


def predicted_balls(ref: Reference, pts: np.ndarray, pairs: np.ndarray):
    """Centre (K, 2) and radius (K,) of the ball each match implies (a similarity from the
    two keypoints' position, size and angle)."""
    r, s = ref.keypoints[pairs[:, 0]], pts[pairs[:, 1]]
    scale = s[:, 2] / r[:, 2]
    theta = np.radians(s[:, 4] - r[:, 4])
    v = ref.centre - r[:, :2]
    c, si = np.cos(theta), np.sin(theta)
    centre = s[:, :2] + scale[:, None] * np.c_[c * v[:, 0] - si * v[:, 1],
                                               si * v[:, 0] + c * v[:, 1]]
    return centre, scale * ref.radius


def vote_candidates(ref: Reference, pts: np.ndarray, pairs: np.ndarray, shape,
                    cfg: VisionConfig, most: int | None = None) -> list[Candidate]:
    """Peaks of the match votes over position and size, most votes first: at most
    ``vote_candidates``, or ``most`` when fewer will be looked at."""
    if len(pairs) < cfg.min_inliers or cfg.vote_candidates == 0:
        return []
    h, w = shape
    centre, radius = predicted_balls(ref, pts, pairs)
    kb = np.floor(np.log(np.maximum(radius, 1.0)) / _SIZE_BIN).astype(int)
    m = _MARGIN_CELLS
    gx, gy = int(np.ceil(w / _CELL_PX)) + 2 * m, int(np.ceil(h / _CELL_PX)) + 2 * m
    ix = (centre[:, 0] // _CELL_PX).astype(int) + m
    iy = (centre[:, 1] // _CELL_PX).astype(int) + m
    keep = (ix >= 0) & (ix < gx) & (iy >= 0) & (iy < gy) & (radius > 4) & (radius < h)
    if not keep.any():
        return []
    k0 = kb[keep].min()
    nk = kb[keep].max() - k0 + 1
    # One vote per scene point and bin: a point matched to several pyramid copies counts once
    # (the distinct (point, bin) pairs as one int64 key each: cheaper than unique rows).
    n_bins = (nk + 2) * gy * gx
    bins = np.ravel_multi_index((kb[keep] - k0 + 1, iy[keep], ix[keep]), (nk + 2, gy, gx))
    cell = np.unique(pairs[keep, 1].astype(np.int64) * n_bins + bins)
    hist = np.bincount(cell % n_bins, minlength=n_bins).astype(np.float32).reshape(nk + 2, gy, gx)
    hist = hist[:-2] + hist[1:-1] + hist[2:]  # neighbouring sizes agree too
    score = np.empty_like(hist)
    for k in range(nk):  # sum over a window of about half the bin's radius
        win = max(1, int(round(0.5 * np.exp((k + k0 + 0.5) * _SIZE_BIN) / _CELL_PX))) | 1
        score[k] = cv2.boxFilter(hist[k], -1, (win, win), normalize=False,
                                 borderType=cv2.BORDER_CONSTANT)
    most = cfg.vote_candidates if most is None else min(most, cfg.vote_candidates)
    return _peaks(score, k0, centre, radius, pairs, cfg, most)


def _peaks(score, k0, centre, radius, pairs, cfg: VisionConfig, most: int) -> list[Candidate]:
    """The ``most`` strongest vote peaks, each suppressing its neighbourhood, with their
    matches."""
    out = []
    while len(out) < most:
        k, iy, ix = np.unravel_index(np.argmax(score), score.shape)
        if score[k, iy, ix] < cfg.min_inliers:
            break
        r = float(np.exp((k + k0 + 0.5) * _SIZE_BIN))
        c = np.array([ix - _MARGIN_CELLS + 0.5, iy - _MARGIN_CELLS + 0.5]) * _CELL_PX
        near = ((np.hypot(*(centre - c).T) < 0.6 * r + _CELL_PX)
                & (radius > r / 2.2) & (radius < r * 2.2))
        sel = pairs[near]
        if len(sel):  # the peak's own estimate: the median of its votes
            c, r = np.median(centre[near], axis=0), float(np.median(radius[near]))
        out.append(Candidate((float(c[0]), float(c[1])), r, int(score[k, iy, ix]), sel))
        # Suppress every size within one radius of the peak: one ball, one candidate.
        y0, y1 = (int((c[1] + e) // _CELL_PX) + _MARGIN_CELLS for e in (-r, r + _CELL_PX))
        x0, x1 = (int((c[0] + e) // _CELL_PX) + _MARGIN_CELLS for e in (-r, r + _CELL_PX))
        score[:, max(0, y0):max(0, y1), max(0, x0):max(0, x1)] = 0
    return out


def contrast_blobs(gray: np.ndarray, cfg: VisionConfig) -> list[tuple[int, int, int, int]]:
    """Compact high-contrast blobs of the frame, largest first, as square boxes (x, y, w, h)."""
    small = cv2.pyrDown(gray).astype(np.float32)  # half size: blobs only, 4x less work
    mean = cv2.blur(small, (5, 5))
    var = cv2.blur(small * small, (5, 5)) - mean * mean
    mask = (var > cfg.region_contrast ** 2).astype(np.uint8)
    # Close the flat insides of the panels so that one ball makes one blob.
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, np.ones((7, 7), np.uint8))
    _, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    H, W = gray.shape
    boxes = []
    for x, y, w, h, area in stats[1:] * (2, 2, 2, 2, 4):
        # A ball makes a compact, roundish blob (at most half of it cut off by the border).
        if (max(w, h) < cfg.region_min_px or area < 0.2 * w * h or max(w, h) > 0.8 * H
                or max(w, h) > 2.2 * min(w, h)):
            continue
        side = int(max(w, h) * 1.3) + 4
        cx, cy = x + w / 2.0, y + h / 2.0
        x0, y0 = int(max(0, cx - side / 2)), int(max(0, cy - side / 2))
        boxes.append((area, (x0, y0, min(side, W - x0), min(side, H - y0))))
    boxes.sort(key=lambda b: -b[0])
    return [b for _, b in boxes[:cfg.region_max_candidates]]


def contrast_peaks(gray: np.ndarray, cfg: VisionConfig) -> list[tuple[int, int, int, int]]:
    """Small balls by centre-surround contrast over scales, strongest first, as square boxes.

    A ball of white and black panels has a far larger grey-level spread than the same
    area of grass, gravel or carpet around it, however fine or busy that texture is (the
    contrast blobs' threshold is passed by the texture too). On the half-size frame, for
    radii up to ``region_max_radius_px``: the standard deviation in a box of about the
    ball's size minus that in the ring of boxes around it; the peaks over position and
    radius, each suppressing its neighbourhood, are the candidates.
    """
    if cfg.contrast_peaks == 0:
        return []
    small = cv2.pyrDown(gray)
    H, W = gray.shape
    radii = np.geomspace(_PEAK_MIN_R, cfg.region_max_radius_px / 2.0, 5)
    halves = [(max(1, int(round(0.7 * r))), max(2, int(round(1.4 * r)))) for r in radii]
    pad = halves[-1][1] + 1
    ssum, ssq = cv2.integral2(cv2.copyMakeBorder(small, pad, pad, pad, pad,
                                                 cv2.BORDER_REFLECT), sdepth=cv2.CV_32S,
                              sqdepth=cv2.CV_64F)
    h, w = small.shape

    def box(table, k):  # sums over the (2k+1)^2 boxes centred on every other pixel
        lo, hi = pad - k, pad + k + 1
        return (table[hi:hi + h:_PEAK_STRIDE, hi:hi + w:_PEAK_STRIDE]
                - table[lo:lo + h:_PEAK_STRIDE, hi:hi + w:_PEAK_STRIDE]
                - table[hi:hi + h:_PEAK_STRIDE, lo:lo + w:_PEAK_STRIDE]
                + table[lo:lo + h:_PEAK_STRIDE, lo:lo + w:_PEAK_STRIDE])

    maps = []
    for ki, ko in halves:
        a1, a2, b1, b2 = box(ssum, ki), box(ssq, ki), box(ssum, ko), box(ssq, ko)
        ni, no = (2 * ki + 1) ** 2, (2 * ko + 1) ** 2 - (2 * ki + 1) ** 2
        vi = a2 / ni - (a1 / ni) ** 2
        vo = (b2 - a2) / no - ((b1 - a1) / no) ** 2
        maps.append(np.sqrt(np.maximum(vi, 0)) - np.sqrt(np.maximum(vo, 0)))
    score = np.stack(maps)
    out = []
    while len(out) < cfg.contrast_peaks:
        k, iy, ix = np.unravel_index(np.argmax(score), score.shape)
        if score[k, iy, ix] < cfg.contrast_peak_min:
            break
        r, rs = radii[k], radii[k] / _PEAK_STRIDE
        score[:, max(0, int(iy - rs)):int(iy + rs + 1), max(0, int(ix - rs)):int(ix + rs + 1)] = -1
        y, x = iy * _PEAK_STRIDE, ix * _PEAK_STRIDE
        # work px: the half-size radius doubled, with contrast_peak_margin radii of margin
        # each side, since the peak's place and radius are coarse
        side = int(2 * cfg.contrast_peak_margin * r * 2) + 4
        x0, y0 = int(max(0, 2 * x - side / 2)), int(max(0, 2 * y - side / 2))
        out.append((x0, y0, min(side, W - x0), min(side, H - y0)))
    return out
