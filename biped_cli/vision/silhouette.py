"""Refine a ball's image centre from its round outline, near a feature-matching estimate.

Feature matching maps the reference (a frontal view of the ball) onto the panels it recognises.
When the ball shows another side, those panels are off-centre, and so is the mapped centre; the
panel scale, though, is right. The outline of a sphere is a circle from any side, so the centre
is taken where a circle of about that radius lies on the strongest radial grey-level edges,
searched in a window around the estimate.
"""

from __future__ import annotations

import cv2
import numpy as np

_WORK_RADIUS_PX = 20.0  # the search runs on a copy scaled so the ball is this big
_ANGLES = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False, dtype=np.float32)
_COS, _SIN = np.cos(_ANGLES), np.sin(_ANGLES)


def _outline_shape(elongation: float, radial_dir) -> tuple[np.ndarray, np.ndarray]:
    """Unit-radius outline points (A, 2) and their unit normals (A, 2): an ellipse stretched
    by elongation along radial_dir (a sphere off the optical axis images as such)."""
    er = np.asarray(radial_dir, np.float32)
    et = np.array([-er[1], er[0]], np.float32)
    pts = elongation * _COS[:, None] * er + _SIN[:, None] * et
    nrm = _COS[:, None] / elongation * er + _SIN[:, None] * et
    return pts.astype(np.float32), (nrm / np.linalg.norm(nrm, axis=1, keepdims=True)).astype(
        np.float32)


def _scores(grad, centres: np.ndarray, radii: np.ndarray, shape, keep=None) -> np.ndarray:
    """Edge score of outlines, (C centres) x (K radii) -> (C, K): mean |gradient . normal| on
    the outline minus mean gradient on a ring just outside it, where the quiet ground is.

    grad: the image's x and y derivatives as the first two of three channels (one remap
    samples both, at the outline and the ring at once). Only outline points whose ring point
    lies inside the image count (a ball cut by the frame edge has no outline there); an
    outline with fewer than half its points inside scores -inf. keep (C, K) bool: only those
    outlines are scored, the others score -inf (each outline's score is its own samples'
    alone, so the kept ones' are as without keep).
    """
    pts, nrm = shape
    h, w = grad.shape[:2]
    full = np.full((len(centres), len(radii)), -np.inf)
    ci, ki = np.nonzero(np.ones(full.shape, bool) if keep is None else keep)
    if not len(ci):
        return full
    c = centres.astype(np.float32)[ci][:, None, :]
    r = radii.astype(np.float32)[ki][:, None, None]
    p = np.concatenate([c + ring * r * pts for ring in (1.0, 1.2)])  # outlines, then rings
    mx, my = np.ascontiguousarray(p[..., 0]), np.ascontiguousarray(p[..., 1])
    at = cv2.remap(grad, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    m = len(ci)
    sx, sy = at[..., 0], at[..., 1]
    edge = np.abs(sx[:m] * nrm[:, 0] + sy[:m] * nrm[:, 1])
    mx, my = mx[m:], my[m:]
    valid = (mx >= 0) & (mx <= w - 1) & (my >= 0) & (my <= h - 1)
    n = valid.sum(axis=1)
    score = ((edge - np.hypot(sx[m:], sy[m:])) * valid).sum(axis=1) / np.maximum(n, 1)
    score[n < 0.5 * len(pts)] = -np.inf
    full[ci, ki] = score
    return full


def off_axis(centre_px, shape_hw, focal_px: float) -> tuple[float, tuple[float, float]]:
    """The outline ellipse of a sphere centred at centre_px in an image of shape_hw (the
    principal point at its centre): its elongation (1 on the optical axis) and the unit
    direction (u, v) it is elongated along, away from the axis."""
    off = np.array([centre_px[0] - shape_hw[1] / 2.0, centre_px[1] - shape_hw[0] / 2.0])
    rho = float(np.hypot(*off))
    if rho <= 1e-6:
        return 1.0, (1.0, 0.0)
    return float(np.hypot(rho, focal_px) / focal_px), (float(off[0] / rho), float(off[1] / rho))


def refine_centre(gray: np.ndarray, centre_px, radius_px: float, search: float = 0.8,
                  focal_px: float | None = None, min_contrast: float = 2.0,
                  radius_range: tuple[float, float] = (0.84, 1.16), inside_px=None,
                  outline=None):
    """Centre (u, v) and radius (px, across the line of sight) of the ball outline near an
    estimate, or None.

    search is the window half-size in radii; radius_range bounds the radius, as multiples of
    radius_px. With focal_px (and the principal point at the
    image centre) the outline is the ellipse a sphere makes off the optical axis, else a
    circle; ``outline`` (elongation, direction), from ``off_axis``, gives that ellipse for
    an image that is a crop of the frame. inside_px (N, 2), the matched points on the ball,
    must lie within the outline: in a cluttered scene the strongest round edge nearby may be
    another object's. None when no outline stands out (edge strength under min_contrast
    times the window's median gradient).
    """
    h, w = gray.shape
    if outline is None and focal_px:
        outline = off_axis(centre_px, gray.shape, focal_px)
    shape = _outline_shape(*(outline or (1.0, (1.0, 0.0))))
    s = _WORK_RADIUS_PX / max(radius_px, 1.0)
    half = (1.0 + search) * radius_px * 1.25 + 3
    x0, y0 = int(max(0, centre_px[0] - half)), int(max(0, centre_px[1] - half))
    x1, y1 = int(min(w, centre_px[0] + half + 1)), int(min(h, centre_px[1] + half + 1))
    if x1 - x0 < 8 or y1 - y0 < 8:
        return None
    crop = cv2.resize(gray[y0:y1, x0:x1], None, fx=s, fy=s,
                      interpolation=cv2.INTER_LINEAR if s > 1 else cv2.INTER_AREA)
    crop = cv2.GaussianBlur(crop.astype(np.float32), (0, 0), 1.0)
    gx, gy = cv2.Sobel(crop, cv2.CV_32F, 1, 0), cv2.Sobel(crop, cv2.CV_32F, 0, 1)
    c0 = np.array([(centre_px[0] - x0) * s, (centre_px[1] - y0) * s])
    inside = None if inside_px is None or not len(inside_px) else \
        (np.asarray(inside_px, np.float64) - (x0, y0)) * s
    best_c, best_r, best = c0, _WORK_RADIUS_PX, -1.0
    grad = np.dstack([gx, gy, np.zeros_like(gx)])  # 3 channels: remap's fast path
    # Coarse-to-fine grid search over centre and radius (working pixels).
    lo, hi = radius_range
    coarse = tuple(np.geomspace(lo, hi, max(3, int(np.ceil(np.log(hi / lo) / 0.08)) + 1)))
    for step, span, rel in ((3.0, search * _WORK_RADIUS_PX * hi, coarse),
                            (1.0, 3.0, (0.95, 1.0, 1.05)), (0.35, 1.0, (0.98, 1.0, 1.02))):
        radii = best_r * np.asarray(rel)
        offs = np.arange(-span, span + 1e-9, step)
        grid = np.stack(np.meshgrid(offs, offs), -1).reshape(-1, 2) + best_c
        keep = None  # the outlines that hold every matched point: the others are not scored
        if inside is not None:
            reach = np.hypot(*(grid[:, None, :] - inside[None]).transpose(2, 0, 1)).max(axis=1)
            keep = ~(reach[:, None] > radii[None, :] + 1.5)
        sc = _scores(grad, grid, radii, shape, keep)
        i, k = np.unravel_index(np.argmax(sc), sc.shape)
        best_c, best_r, best = grid[i], float(radii[k]), float(sc[i, k])
    background = float(np.median(np.hypot(gx, gy)))
    if not np.isfinite(best) or best < min_contrast * max(background, 1.0):
        return None
    return (float(best_c[0] / s + x0), float(best_c[1] / s + y0)), best_r / s


def outline_radius(gray: np.ndarray, centre_px, radius_px: float, focal_px: float | None = None,
                   span: float = 0.2) -> float | None:
    """The across-radius (px) of the ball's outline, measured to a fraction of a pixel.

    Along 48 directions from the centre, the outline is where the grey level changes most
    within ``span`` (a fraction) of radius_px; the answer is a trimmed mean of those radii
    about their median, so panel seams near the rim and clutter at a few angles do not count.
    None when too few directions lie inside the image.
    """
    h, w = gray.shape
    s = 40.0 / max(radius_px, 1.0)  # resample so the ball is 40 px: sub-pixel steps
    half = (1.0 + span) * radius_px + 4
    x0, y0 = int(max(0, centre_px[0] - half)), int(max(0, centre_px[1] - half))
    x1, y1 = int(min(w, centre_px[0] + half + 1)), int(min(h, centre_px[1] + half + 1))
    if x1 - x0 < 8 or y1 - y0 < 8:
        return None
    crop = cv2.resize(gray[y0:y1, x0:x1], None, fx=s, fy=s, interpolation=cv2.INTER_CUBIC
                      if s > 1 else cv2.INTER_AREA).astype(np.float32)
    crop = cv2.GaussianBlur(crop, (0, 0), 1.0)
    gx, gy = cv2.Sobel(crop, cv2.CV_32F, 1, 0), cv2.Sobel(crop, cv2.CV_32F, 0, 1)
    off = np.array([centre_px[0] - w / 2.0, centre_px[1] - h / 2.0])
    rho = float(np.hypot(*off))
    pts, nrm = _outline_shape(float(np.hypot(rho, focal_px) / focal_px), off / rho) \
        if focal_px and rho > 1e-6 else _outline_shape(1.0, (1.0, 0.0))
    c = np.array([(centre_px[0] - x0) * s, (centre_px[1] - y0) * s], np.float32)
    scales = np.linspace(1.0 - span, 1.0 + span, 81, dtype=np.float32)
    p = c + 40.0 * scales[None, :, None] * pts[:, None, :]  # (A, S, 2)
    mx, my = np.ascontiguousarray(p[..., 0]), np.ascontiguousarray(p[..., 1])
    sx = cv2.remap(gx, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    sy = cv2.remap(gy, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    g = np.abs(sx * nrm[:, None, 0] + sy * nrm[:, None, 1])
    hh, ww = crop.shape
    inside = ((mx >= 1) & (mx <= ww - 2) & (my >= 1) & (my <= hh - 2)).all(axis=1)
    if inside.sum() < 0.4 * len(pts):
        return None
    gi = g[inside]
    # The outline is the outermost strong edge: panel seams lie inside it, quiet ground out.
    strong = gi >= 0.6 * gi.max(axis=1, keepdims=True)
    k = len(scales) - 1 - np.argmax(strong[:, ::-1], axis=1)
    # climb to the local peak of that edge, then a parabola through it and its neighbours
    for _ in range(3):
        up = np.clip(k + 1, 0, len(scales) - 1)
        k = np.where(gi[np.arange(len(k)), up] > gi[np.arange(len(k)), k], up, k)
        dn = np.clip(k - 1, 0, len(scales) - 1)
        k = np.where(gi[np.arange(len(k)), dn] > gi[np.arange(len(k)), k], dn, k)
    kk = np.clip(k, 1, len(scales) - 2)
    a, b, cc = (gi[np.arange(len(kk)), kk + d] for d in (-1, 0, 1))
    den = a - 2 * b + cc
    frac = np.where(np.abs(den) > 1e-9, 0.5 * (a - cc) / np.where(den == 0, 1, den), 0.0)
    r = scales[kk] + np.clip(frac, -1, 1) * (scales[1] - scales[0])
    med = float(np.median(r))
    near = r[np.abs(r - med) < 0.04]
    return float(near.mean() if len(near) >= 0.3 * len(r) else med) * radius_px
