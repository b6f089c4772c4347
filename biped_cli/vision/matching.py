"""Matching and verification: putative matches, a robust fit, and the checks a ball must pass.

Matches keep the ``knn_candidates`` nearest scene points per reference point, since a ball
repeats its panels and the nearest descriptor is often a twin panel. A fitted transform is only
accepted after verification: enough distinct inlier points, a near-round mapping of a plausible
size (``msac``), and the reference warped into the scene must correlate with what is there.
Otherwise the answer is None, never a guess.
"""

from __future__ import annotations

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.vision.detectors import descriptor_scale, features, norm
from biped_cli.vision.msac import fit_transform
from biped_cli.vision.reference import Reference

_VIEWS_FITTED = 2  # views tried per candidate, most matches first
_VIEW_SHARE = 0.5  # ... and only those with at least this share of the most-matched's


def match(ref: Reference, desc: np.ndarray, cfg: VisionConfig) -> np.ndarray:
    """Putative matches (K, 2) [reference index, scene index] by ratio or threshold test."""
    k = min(cfg.knn_candidates + (1 if cfg.match_mode == "ratio" else 0), len(desc))
    if k == 0 or (cfg.match_mode == "ratio" and k < 2):
        return np.zeros((0, 2), int)
    dtype = cv2.CV_32S if norm(ref.detector) == cv2.NORM_HAMMING else cv2.CV_32F
    dist, idx = cv2.batchDistance(ref.descriptors, desc, dtype, normType=norm(ref.detector),
                                  K=k)  # each reference point's k nearest, nearest first
    dist = dist.astype(np.float64)
    if cfg.match_mode == "ratio":  # keep the k-1 nearest that pass against the k-th
        ok = dist[:, :-1] < cfg.ratio_threshold * dist[:, -1:]
        idx = idx[:, :-1]
    else:
        ok = dist < cfg.distance_threshold * descriptor_scale(ref.detector)
    rows = np.nonzero(ok)[0]
    return np.unique(np.c_[rows, idx[ok]], axis=0).reshape(-1, 2).astype(int)


def ncc(ref: Reference, a: np.ndarray, gray: np.ndarray, view: int = 0) -> float:
    """Correlation between the reference (or its view) warped by a and the image, inside
    the object."""
    h, w = gray.shape
    vg, vm = ref.views[view] if ref.views else (ref.gray, ref.mask)
    warped = cv2.warpAffine(vg, a, (w, h), flags=cv2.INTER_LINEAR)
    m = cv2.warpAffine(vm, a, (w, h), flags=cv2.INTER_NEAREST) > 127
    m = cv2.erode(m.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    if m.sum() < 30:
        return -1.0
    x, y = warped[m].astype(np.float64), gray[m].astype(np.float64)
    x, y = x - x.mean(), y - y.mean()
    den = np.sqrt((x * x).sum() * (y * y).sum())
    return float((x * y).sum() / den) if den > 0 else -1.0


def verify(ref: Reference, pts: np.ndarray, pairs: np.ndarray, gray: np.ndarray,
           cfg: VisionConfig, size_range) -> dict | None:
    """Fit reference -> image on the matches and check it; a result dict or None.

    Each view of the reference (``reference.tilted_view``) is fitted on its own matches, the
    views with most matches first; the best-correlating view that passes is the answer.
    size_range bounds the imaged ball diameter (image px).
    """
    if len(pairs) < cfg.min_inliers:
        return None
    view_of = ref.view_of[pairs[:, 0]] if ref.view_of is not None else np.zeros(len(pairs), int)
    counts = np.bincount(view_of)
    best = None
    order = np.argsort(-counts, kind="stable")[:_VIEWS_FITTED]
    for v in order:  # a view with far fewer matches than the best-matched one shows less
        if counts[v] < max(cfg.min_inliers, _VIEW_SHARE * counts[order[0]]):
            break
        found = _verify_view(ref, pts, pairs[view_of == v], gray, cfg, size_range, int(v))
        if found is not None and (best is None or found["ncc"] > best["ncc"]):
            best = found
        if best is not None and best["ncc"] >= cfg.trusted_ncc:
            break  # this view shows the ball's side: no other will do better
    return best


def _verify_view(ref, pts, pairs, gray, cfg: VisionConfig, size_range, view: int):
    a, inl = fit_transform(ref.keypoints[pairs[:, 0], :2], pts[pairs[:, 1], :2], cfg,
                           size_range, max(ref.gray.shape), np.random.default_rng(cfg.seed))
    if a is None:
        return None
    n_inl = len(np.unique(pairs[inl, 1]))  # distinct scene points: pyramid copies count once
    if n_inl < cfg.min_inliers or n_inl < cfg.min_inlier_ratio * len(np.unique(pairs[:, 1])):
        return None
    score = ncc(ref, a, gray, view)
    if score < cfg.min_ncc:
        return None
    return dict(affine=a, pts=pts, pairs=pairs, inliers=inl, n_inliers=n_inl, ncc=score,
                view=view)


def search_region(ref: Reference, det, gray: np.ndarray, box, cfg: VisionConfig) -> dict | None:
    """Describe one region (x, y, w, h) afresh, resized so a ball filling it is
    ``region_target_px`` wide, and verify; the result in frame pixels, or None."""
    x, y, w, h = box
    scale = float(np.clip(cfg.region_target_px / max(w, h), 0.5, 6.0))
    crop = gray[y:y + h, x:x + w]
    interp = cv2.INTER_CUBIC if scale > 1 else cv2.INTER_AREA
    crop = cv2.resize(crop, None, fx=scale, fy=scale, interpolation=interp)
    pts, desc = features(det, crop, cfg.n_scene_points)
    if desc is None or len(pts) < cfg.min_inliers:
        return None
    side = max(crop.shape)  # the region was cut around one candidate: the ball roughly fills it
    found = verify(ref, pts, match(ref, desc, cfg), crop, cfg, (0.3 * side, 1.6 * side))
    if found is None:
        return None
    # Back to frame pixels: undo the resize, then the crop offset.
    found["affine"] = found["affine"] / scale
    found["affine"][:, 2] += (x, y)
    pts = pts.copy()
    pts[:, :2] = pts[:, :2] / scale + (x, y)
    pts[:, 2] /= scale
    found["pts"] = pts
    return found
