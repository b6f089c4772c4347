"""Static stability geometry: centre of pressure, support polygon and the ZMP criterion.

Pure numpy, no simulator: the simulator supplies contact points and forces, this module
answers the thesis's question (4.7, 9.4.4) "is the ZMP inside the support polygon?".
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def center_of_pressure(points: np.ndarray, normal_forces_n: np.ndarray) -> np.ndarray | None:
    """Force-weighted mean (x, y) of contact points; None when there is no load.

    On flat ground the centre of pressure of the normal contact forces is the ZMP. The walk's
    ``FootLoads.zmp_x`` is the same quantity summed per foot (see there why it stays).
    """
    forces = np.asarray(normal_forces_n, dtype=float).reshape(-1)
    if forces.size == 0:
        return None
    pts = np.asarray(points, dtype=float).reshape(forces.size, -1)
    total = float(forces.sum())
    if total <= 0.0:
        return None
    return (forces[:, None] * pts[:, :2]).sum(axis=0) / total


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (Andrew's monotone chain).

    Returns an (M, 2) array without repeating the first vertex; collinear points are dropped.
    Fewer than three distinct points give the distinct points themselves (a degenerate hull).
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]  # by x, then y; then without repeats
    pts = pts[np.concatenate(([True], np.any(pts[1:] != pts[:-1], axis=1)))[:len(pts)]]
    if len(pts) < 3:
        return pts

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[np.ndarray] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    upper: list[np.ndarray] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def sole_corners(soles: Sequence[tuple[np.ndarray, np.ndarray]], toe_m: float, heel_m: float,
                 half_width_m: float, below_m: float = 0.0) -> np.ndarray:
    """The corners (x, y) of the soles' rectangles, ``toe_m`` ahead of and ``heel_m`` behind
    each ankle, ``half_width_m`` to each side and ``below_m`` under it, for each sole given as
    (ankle position, 3x3 rotation): an (4 n, 2) array whose convex hull is the support polygon
    (``sole_polygon``). Its x-extent is the hull's, so ``sagittal_margin`` needs no hull."""
    if not soles:
        return np.zeros((0, 2))
    offsets = np.array([[[dx], [dy], [-below_m]] for dx in (toe_m, -heel_m)
                        for dy in (-half_width_m, half_width_m)])
    # one stacked product per sole: the same floats as a product per corner (BLAS gemv each)
    return np.concatenate([
        (np.asarray(ankle, float) + np.matmul(np.asarray(rot, float), offsets)[:, :, 0])[:, :2]
        for ankle, rot in soles])


def sole_polygon(soles: Sequence[tuple[np.ndarray, np.ndarray]], toe_m: float, heel_m: float,
                 half_width_m: float, below_m: float = 0.0) -> np.ndarray:
    """The support polygon of the soles in contact: the convex hull (x, y) of their corners
    (``sole_corners``)."""
    corners = sole_corners(soles, toe_m, heel_m, half_width_m, below_m)
    return convex_hull(corners) if len(corners) else corners


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    denom = float(ab @ ab)
    t = 0.0 if denom == 0.0 else float(np.clip((p - a) @ ab / denom, 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def signed_distance(point: Sequence[float], polygon: np.ndarray) -> float:
    """Distance (m) from a 2-D point to a convex polygon's boundary: + inside, - outside.

    A degenerate polygon (a point or a segment, e.g. a foot on its edge) has no inside, so the
    distance is always <= 0; an empty polygon gives -inf.
    """
    poly = np.asarray(polygon, dtype=float).reshape(-1, 2)
    p = np.asarray(point, dtype=float)[:2]
    if len(poly) == 0:
        return float("-inf")
    if len(poly) == 1:
        return -float(np.linalg.norm(p - poly[0]))
    edges = [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
    dist = min(_segment_distance(p, a, b) for a, b in edges)
    if len(poly) < 3:
        return -dist
    inside = all(
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0 for a, b in edges
    )
    return dist if inside else -dist


def sagittal_margin(point: Sequence[float], polygon: np.ndarray) -> float:
    """Fore-aft distance (m) of a point inside the polygon's x-extent: + inside, - outside.

    The criterion for a robot whose frontal plane is held by a guide: only the sagittal
    position of the ZMP decides whether it tips. ``polygon`` may be any points whose convex
    hull the polygon is (the same x-extent: ``sole_corners``).
    """
    poly = np.asarray(polygon, dtype=float).reshape(-1, 2)
    if len(poly) == 0:
        return float("-inf")
    x = float(np.asarray(point, dtype=float)[0])
    return min(x - float(poly[:, 0].min()), float(poly[:, 0].max()) - x)


def is_stable(
    margin_m: float,
    tilt_deg: float,
    height_m: float,
    *,
    min_margin_m: float,
    max_tilt_deg: float,
    min_height_m: float,
) -> bool:
    """The stability criterion: ZMP at least `min_margin_m` inside the support polygon,
    torso within `max_tilt_deg` of upright and its origin at least `min_height_m` high.

    Not ``locomotion.falls``: this is the learning stance's margin criterion (thesis 4.7, ends
    an episode before any fall); that one says when a walk has already fallen, and why."""
    return bool(
        np.isfinite(margin_m)
        and margin_m >= min_margin_m
        and abs(tilt_deg) <= max_tilt_deg
        and height_m >= min_height_m
    )
