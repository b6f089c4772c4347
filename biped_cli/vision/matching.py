"""Matching and verification: putative matches, a robust fit, and the checks a ball must pass.

Matches keep the ``knn_candidates`` nearest scene points per reference point, since a ball
repeats its panels and the nearest descriptor is often a twin panel. A fitted transform is only
accepted after verification: enough distinct inlier points, a near-round mapping of a plausible
size (``msac``), and the reference warped into the scene must correlate with what is there.
Otherwise the answer is None, never a guess.
"""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.vision.deblur import deblurred_regions
from biped_cli.vision.detectors import descriptor_scale, features, norm
from biped_cli.vision.msac import fit_transform
from biped_cli.vision.reference import Reference


def match(ref: Reference, desc: np.ndarray, cfg: VisionConfig, views: str = "all") -> np.ndarray:
    """Putative matches (K, 2) [reference index, scene index] by ratio or threshold test.

    views: "own" (the reference's own points), "synthesised" (the other views' points) or
    "all" (both). The two are matched apart, so that a panel's twin in another view does not
    fail the ratio test."""
    if ref.view_of is None or len(ref.views) <= 1:
        if views == "synthesised":
            return np.zeros((0, 2), int)
        return _match(ref.descriptors, ref.detector, desc, cfg)
    if views == "all":
        return np.concatenate([match(ref, desc, cfg, "own"),
                               match(ref, desc, cfg, "synthesised")])
    keep = np.nonzero((ref.view_of == 0) if views == "own" else (ref.view_of > 0))[0]
    pairs = _match(ref.descriptors[keep], ref.detector, desc, cfg)
    return np.c_[keep[pairs[:, 0]], pairs[:, 1]] if len(pairs) else pairs


def _match(descriptors: np.ndarray, detector: str, desc: np.ndarray, cfg: VisionConfig):
    k = min(cfg.knn_candidates + (1 if cfg.match_mode == "ratio" else 0), len(desc))
    if k == 0 or (cfg.match_mode == "ratio" and k < 2):
        return np.zeros((0, 2), int)
    dtype = cv2.CV_32S if norm(detector) == cv2.NORM_HAMMING else cv2.CV_32F
    dist, idx = cv2.batchDistance(descriptors, desc, dtype, normType=norm(detector),
                                  K=k)  # each reference point's k nearest, nearest first
    dist = dist.astype(np.float64)
    if cfg.match_mode == "ratio":  # keep the k-1 nearest that pass against the k-th
        ok = dist[:, :-1] < cfg.ratio_threshold * dist[:, -1:]
        idx = idx[:, :-1]
    else:
        ok = dist < cfg.distance_threshold * descriptor_scale(detector)
    # Sorted by reference, then scene index, as np.unique(axis=0) gives, on one int64 key
    # (a row-wise unique sorts structured records: several times slower).
    rows, cols = np.nonzero(ok)
    key = np.unique(rows.astype(np.int64) * len(desc) + idx[rows, cols])
    return np.c_[key // len(desc), key % len(desc)].astype(int)


def ncc(ref: Reference, a: np.ndarray, gray: np.ndarray, view: int = 0) -> float:
    """Correlation between the reference (or its view) warped by a and the image, inside
    the object."""
    h, w = gray.shape
    vg, vm = ref.views[view] if ref.views else (ref.gray, ref.mask)
    warped = cv2.warpAffine(vg, a, (w, h), flags=cv2.INTER_LINEAR)
    m = cv2.warpAffine(vm, a, (w, h), flags=cv2.INTER_NEAREST)  # 0 or 255 (masks are)
    # Only the object's box (and a pixel round it, for the erosion) is looked at: the same
    # pixels in the same order as over the whole frame, for a fraction of the work.
    bx, by, bw, bh = cv2.boundingRect(m)
    if bw * bh < 30:
        return -1.0
    box = np.s_[max(by - 1, 0):by + bh + 1, max(bx - 1, 0):bx + bw + 1]
    m = cv2.erode((m[box] > 127).astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    if m.sum() < 30:
        return -1.0
    x, y = warped[box][m].astype(np.float64), gray[box][m].astype(np.float64)
    x, y = x - x.mean(), y - y.mean()
    den = np.sqrt((x * x).sum() * (y * y).sum())
    return float((x * y).sum() / den) if den > 0 else -1.0


def verify(ref: Reference, pts: np.ndarray, pairs: np.ndarray, gray: np.ndarray,
           cfg: VisionConfig, size_range, views: int | None = None) -> dict | None:
    """Fit reference -> image on the matches and check it; a result dict or None.

    The reference's own matches are fitted first, then (unless ``views`` is 1) those of up to
    ``views_fitted`` synthesised views (``reference.tilted_view``), most matched first, each
    on its own; the best-correlating fit that passes is the answer. size_range bounds the
    imaged ball diameter (image px).
    """
    if len(pairs) < cfg.min_inliers:
        return None
    view_of = ref.view_of[pairs[:, 0]] if ref.view_of is not None else np.zeros(len(pairs), int)
    counts = np.bincount(view_of, minlength=max(1, len(ref.views)))
    best = None
    # The reference itself first, then the synthesised views with the most matches.
    order = [0] + [v for v in np.argsort(-counts, kind="stable") if v != 0]
    for v in order[:views or 1 + cfg.views_fitted]:
        if counts[v] < cfg.min_inliers or (v > 0 and counts[v] < counts[0]):
            continue  # a view with fewer matches than the reference's own sees less of it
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


def search_region(ref: Reference, det, gray: np.ndarray, box, cfg: VisionConfig,
                  own_only: bool = False, deblur: bool = False,
                  strict: bool = False) -> dict | None:
    """Describe one region (x, y, w, h) afresh, resized so a ball filling it is
    ``region_target_px`` wide, and verify; the result in frame pixels, or None.

    ``own_only``: match and fit the reference's own points only, at that one width (the
    quick look for a ball showing the reference's side).

    When that fails, the region is described again at each ``region_retry_px`` width: a
    small, motion-blurred ball upscaled to the full width keeps its blur, widened with it,
    and ORB finds no corners on it; less upscaled, its panels stay sharp enough. A smaller
    region has fewer pixels to correlate, so a retry must correlate at least
    ``region_retry_min_ncc`` with ``region_retry_min_inliers`` inliers (chance patterns
    reach ``min_ncc`` more easily there).

    ``deblur``: search only the region with a motion blur undone (``biped_cli.vision.deblur``),
    the last resort for a small region that verified no other way.

    ``strict``: verify at the retry's bar from the first width on (a large region, described
    afresh, scaled down: on gravel a chance pattern of its points reaches ``min_ncc``)."""
    hard = replace(cfg, min_ncc=max(cfg.min_ncc, cfg.region_retry_min_ncc),
                   min_inliers=max(cfg.min_inliers, cfg.region_retry_min_inliers))
    if deblur:
        return _search_deblurred(ref, det, gray, box, hard)
    found = _search_region_at(ref, det, gray, box, hard if strict else cfg,
                              cfg.region_target_px, own_only)
    if found is not None or own_only:
        return found
    for target in cfg.region_retry_px:
        found = _search_region_at(ref, det, gray, box, hard, target)
        if found is not None:
            return found
    return None


def _search_deblurred(ref: Reference, det, gray: np.ndarray, box, strict: VisionConfig):
    """The region with each blur length of ``deblur_lengths_px`` undone, searched at every
    width and verified as strictly as a retry (the filter's ringing adds edges that chance
    matches can use); the first that verifies, or None."""
    for sharp in deblurred_regions(gray, box, strict.deblur_lengths_px, strict.deblur_nsr):
        for target in (strict.region_target_px, *strict.region_retry_px):
            found = _search_region_at(ref, det, sharp, box, strict, target)
            if found is not None:
                return found
    return None


def _search_region_at(ref: Reference, det, gray: np.ndarray, box, cfg: VisionConfig,
                      target: float, own_only: bool = False) -> dict | None:
    x, y, w, h = box
    scale = float(np.clip(target / max(w, h), 0.5, 6.0))
    crop = gray[y:y + h, x:x + w]
    interp = cv2.INTER_CUBIC if scale > 1 else cv2.INTER_AREA
    crop = cv2.resize(crop, None, fx=scale, fy=scale, interpolation=interp)
    pts, desc = features(det, crop, cfg.n_scene_points)
    if desc is None or len(pts) < cfg.min_inliers:
        return None
    side = max(crop.shape)  # the region was cut around one candidate: the ball roughly fills it
    found = verify(ref, pts, match(ref, desc, cfg, "own" if own_only else "all"), crop, cfg,
                   (0.3 * side, 1.6 * side), views=1 if own_only else None)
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
