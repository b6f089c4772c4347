"""Robust fitting of the reference-to-scene transform: MSAC over plausible samples only.

The thesis's MATLAB (App. D) calls estimateGeometricTransform, which runs MSAC (RANSAC with a
truncated quadratic score). This is the same idea, vectorised with numpy and seeded, plus one
twist for a soccer ball: a sample whose transform could not image a ball (mirrored, squashed,
far too big or small) is dropped before it is scored. On a ball's repeated panels, collapsed
transforms otherwise collect many chance inliers.
"""

from __future__ import annotations

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig

_CHUNK = 250  # samples scored at once


def _solve_affine(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Least-squares affine (2x3) taking src (N, 2) to dst (N, 2)."""
    a = np.c_[src, np.ones(len(src))]
    return np.linalg.lstsq(a, dst, rcond=None)[0].T


def plausible(models: np.ndarray, cfg: VisionConfig, size_range, ref_size: float) -> np.ndarray:
    """Which (M, 2, 3) models can image a ball: orientation kept, near-round, sized right."""
    m = models[:, :, :2]
    det = m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
    fro2 = (m ** 2).sum(axis=(1, 2))
    # Singular values from det and Frobenius norm: s1^2 + s2^2 = fro2, s1 * s2 = |det|.
    disc = np.sqrt(np.maximum(fro2 ** 2 - 4 * det ** 2, 0.0))
    s1, s2 = np.sqrt((fro2 + disc) / 2), np.sqrt(np.maximum((fro2 - disc) / 2, 0.0))
    size = np.sqrt(np.abs(det)) * ref_size
    return ((det > 0) & (s1 <= cfg.max_anisotropy * np.maximum(s2, 1e-12))
            & (size > size_range[0]) & (size < size_range[1]))


def _hypotheses(src: np.ndarray, dst: np.ndarray, idx: np.ndarray, n_min: int):
    """Transforms (M, 2, 3) through the sampled point sets idx (M, n_min), and which exist."""
    s, d = src[idx], dst[idx]  # (M, n, 2)
    if n_min == 3:
        a = np.concatenate([s, np.ones((len(idx), 3, 1))], axis=2)
        ok = np.abs(np.linalg.det(a)) > 1e-6
        x = np.linalg.solve(np.where(ok[:, None, None], a, np.eye(3)), d)  # (M, 3, 2)
        return np.transpose(x, (0, 2, 1)), ok
    # similarity from two points: complex-number ratio of the two segments
    zs = (s[:, 1, 0] - s[:, 0, 0]) + 1j * (s[:, 1, 1] - s[:, 0, 1])
    zd = (d[:, 1, 0] - d[:, 0, 0]) + 1j * (d[:, 1, 1] - d[:, 0, 1])
    ok = np.abs(zs) > 1e-6
    q = np.where(ok, zd / np.where(ok, zs, 1), 0)
    t = (d[:, 0, 0] + 1j * d[:, 0, 1]) - q * (s[:, 0, 0] + 1j * s[:, 0, 1])
    return np.stack([np.stack([q.real, -q.imag, t.real], 1),
                     np.stack([q.imag, q.real, t.imag], 1)], 1), ok


def _best_sample(src, dst, cfg: VisionConfig, size_range, ref_size, rng, n_min):
    """The best-scoring plausible sampled transform, or None.

    Samples are drawn in chunks; sampling stops once the best transform's inlier fraction w
    makes a missed better one unlikely (1 - w^n_min)^drawn < 1 %, as adaptive RANSAC does,
    and at cfg.max_iterations in any case.
    """
    k = len(src)
    sh, d32 = np.column_stack((src, np.ones(k))).astype(np.float32), dst.astype(np.float32)
    t2 = cfg.reprojection_px ** 2
    best, best_cost, drawn = None, np.inf, 0
    while drawn < cfg.max_iterations:
        n = min(_CHUNK, cfg.max_iterations - drawn)
        drawn += n
        idx = rng.integers(0, k, (n, n_min))
        distinct = idx[:, 0] != idx[:, 1]
        if n_min == 3:
            distinct &= (idx[:, 2] != idx[:, 0]) & (idx[:, 2] != idx[:, 1])
        models, ok = _hypotheses(src, dst, idx[distinct], n_min)
        ok &= plausible(models, cfg, size_range, ref_size)
        if ok.any():
            models = models[ok].astype(np.float32)
            r = np.matmul(sh, models.transpose(0, 2, 1)) - d32  # (M, K, 2)
            r *= r
            res2 = r[..., 0] + r[..., 1]  # (M, K); a numpy sum over an axis of 2 costs 4x
            cost = np.minimum(res2, t2).sum(axis=1)
            i = int(np.argmin(cost))
            if cost[i] < best_cost:
                best, best_cost = models[i].astype(np.float64), cost[i]
                w = float((res2[i] < t2).mean())
        if best is not None and (1.0 - w ** n_min) ** drawn < 0.01:
            break
    return best


def fit_transform(src: np.ndarray, dst: np.ndarray, cfg: VisionConfig, size_range,
                  ref_size: float, rng: np.random.Generator):
    """Robust src -> dst transform (2x3) and inlier mask, or (None, None).

    size_range bounds the imaged reference size (px); ref_size is the reference's side (px).
    """
    k = len(src)
    n_min = 3 if cfg.transform == "affine" else 2
    if k < max(n_min, cfg.min_inliers):
        return None, None
    best = _best_sample(src, dst, cfg, size_range, ref_size, rng, n_min)
    if best is None:
        return None, None
    sh = np.column_stack((src, np.ones(k)))
    t2 = cfg.reprojection_px ** 2
    for _ in range(3):  # refine on the inliers, as MSAC implementations do
        inl = ((sh @ best.T - dst) ** 2).sum(axis=1) < t2
        if inl.sum() < n_min:
            return None, None
        best = _solve_affine(src[inl], dst[inl]) if cfg.transform == "affine" else \
            cv2.estimateAffinePartial2D(src[inl], dst[inl], method=cv2.LMEDS)[0]
        if best is None or not plausible(best[None], cfg, size_range, ref_size)[0]:
            return None, None
    inl = ((sh @ best.T - dst) ** 2).sum(axis=1) < t2
    return best, inl
