"""The cheaper placing stage computes what the plain forms did, to the bit: the matched points'
dots against cv2.circle, the blocked product against one cv2.gemm, the scored subset of
outlines against scoring them all, the 3-channel remap against single-channel ones."""

from __future__ import annotations

import cv2
import numpy as np

from biped_cli.vision import ballmask, placer, silhouette


def test_the_dots_are_cv2_circles():
    rng = np.random.default_rng(3)
    for trial in range(300):
        h, w = (int(v) for v in rng.integers(5, 60, 2))
        pts = rng.uniform(-6, max(h, w) + 6, (int(rng.integers(1, 30)), 2))
        if trial % 3 == 0:
            pts = np.round(pts * 2) / 2  # exact halves: the rounding rule
        drawn = np.zeros((h, w), np.uint8)
        for u, v in pts:
            cv2.circle(drawn, (int(round(u)), int(round(v))), 2, 1, -1)
        assert np.array_equal(drawn > 0, ballmask._dots((h, w), pts))


def test_the_blocked_product_is_one_gemm():
    rng = np.random.default_rng(4)
    w = rng.normal(size=(64, 24)).astype(np.float32)
    for n in (1, 99, 100, 127, 128, 129, 171, 256, 533, 1445):
        z = rng.normal(size=(n, 64)).astype(np.float32)
        assert np.array_equal(placer._product(z, w), cv2.gemm(z, w, 1.0, None, 0.0)), n


def _plain_scores(gx, gy, centres, radii, shape):
    """Every outline scored, one remap per derivative and ring (as before the speed pass)."""
    pts, nrm = shape
    h, w = gx.shape
    c = centres.astype(np.float32)[:, None, None, :]
    r = radii.astype(np.float32)[None, :, None, None]
    out = []
    for ring in (1.0, 1.2):
        p = (c + ring * r * pts).reshape(-1, len(pts), 2)
        mx, my = np.ascontiguousarray(p[..., 0]), np.ascontiguousarray(p[..., 1])
        sx = cv2.remap(gx, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
        sy = cv2.remap(gy, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
        out.append(np.abs(sx * nrm[:, 0] + sy * nrm[:, 1]) if ring == 1.0 else np.hypot(sx, sy))
    valid = (mx >= 0) & (mx <= w - 1) & (my >= 0) & (my <= h - 1)
    n = valid.sum(axis=1)
    score = ((out[0] - out[1]) * valid).sum(axis=1) / np.maximum(n, 1)
    score[n < 0.5 * len(pts)] = -np.inf
    return score.reshape(len(centres), len(radii))


def test_scoring_a_subset_of_outlines_scores_them_as_all():
    rng = np.random.default_rng(5)
    shape = silhouette._outline_shape(1.1, (0.6, 0.8))
    for _ in range(20):
        h, w = (int(v) for v in rng.integers(30, 90, 2))
        gx, gy = (rng.normal(size=(h, w)).astype(np.float32) * 40 for _ in range(2))
        centres = rng.uniform(-5, max(h, w) + 5, (int(rng.integers(1, 60)), 2))
        radii = rng.uniform(5, 30, int(rng.integers(1, 6)))
        keep = rng.random((len(centres), len(radii))) < 0.6
        grad = np.dstack([gx, gy, np.zeros_like(gx)])
        plain = _plain_scores(gx, gy, centres, radii, shape)
        assert np.array_equal(silhouette._scores(grad, centres, radii, shape), plain)
        assert np.array_equal(silhouette._scores(grad, centres, radii, shape, keep),
                              np.where(keep, plain, -np.inf))
