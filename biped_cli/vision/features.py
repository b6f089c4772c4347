"""Find the soccer ball in a camera frame by feature matching (thesis 6.4.1, 9.2).

The thesis pipeline — strongest points in reference and scene, descriptors, putative matches,
a robust affine fit, the reference outline mapped into the scene — runs here on regions of the
frame rather than only on the whole frame, because a far ball is a few dozen pixels wide:

1. The reference is described at several scales (a small pyramid), so its features exist at
   the sizes a far ball shows.
2. Candidate regions are the compact high-contrast blobs of the frame (a black-and-white ball on
   grass); each is cut out and resized so the ball is ``region_target_px`` wide, which gives the
   detector enough pixels on a 30 px ball and keeps the work per frame small.
3. Matches keep the ``knn_candidates`` nearest scene points per reference point, since a ball
   repeats its panels and the nearest descriptor is often a twin panel.
4. A fitted transform is only accepted after verification: enough inliers, a near-round mapping
   (a sphere looks round from anywhere), and the reference warped into the scene must correlate
   with what is there. Otherwise the answer is None, never a guess.
5. If no region verifies, the whole frame is tried as the thesis does (``full_frame_fallback``).
6. The centre is refined on the ball's round outline (``biped_cli.vision.silhouette``), since the
   reference shows one side of the ball and the scene may show another.
"""

# size: the thesis pipeline in one place; its split into candidates and matching is under way

from __future__ import annotations

import time
from dataclasses import dataclass

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.vision.msac import fit_transform
from biped_cli.vision.silhouette import refine_centre

_DESCRIPTOR_SCALE = {"sift": 512.0, "surf": 1.0, "orb": 256.0}


def available_detectors() -> tuple[str, ...]:
    """Detector names this OpenCV build supports."""
    names = ["sift", "orb"]
    if hasattr(cv2, "xfeatures2d") and hasattr(cv2.xfeatures2d, "SURF_create"):
        names.insert(0, "surf")
    return tuple(names)


def make_detector(name: str, n_points: int):
    """An OpenCV Feature2D keeping about the n_points strongest points (cf. find_obj.py)."""
    if name == "sift":
        return cv2.SIFT_create(nfeatures=n_points, contrastThreshold=0.02, edgeThreshold=12)
    if name == "orb":
        return cv2.ORB_create(nfeatures=n_points, scaleFactor=1.2, nlevels=6, edgeThreshold=15,
                              patchSize=15, fastThreshold=12)
    if name == "surf":
        if "surf" not in available_detectors():
            raise ConfigError("detector 'surf' needs OpenCV's non-free contrib build "
                              "(cv2.xfeatures2d.SURF_create), absent here; use sift or orb")
        return cv2.xfeatures2d.SURF_create(hessianThreshold=100, extended=False)
    raise ConfigError(f"unknown detector {name!r}; use one of {', '.join(available_detectors())}")


def _norm(name: str) -> int:
    return cv2.NORM_HAMMING if name == "orb" else cv2.NORM_L2


def _features(detector, gray: np.ndarray, n_points: int, mask=None):
    """Keypoints as an (N, 4) array [x, y, size, response] and their descriptors."""
    kps, desc = detector.detectAndCompute(gray, mask)
    if desc is None or not kps:
        return np.zeros((0, 4), np.float32), None
    order = np.argsort([-k.response for k in kps])[:n_points]  # SURF has no point limit
    pts = np.array([[kps[i].pt[0], kps[i].pt[1], kps[i].size, kps[i].response] for i in order],
                   np.float32)
    return pts, desc[order]


@dataclass(frozen=True)
class Reference:
    """A reference image described once: features over a small pyramid, in reference px."""

    detector: str
    gray: np.ndarray
    mask: np.ndarray  # uint8, 255 on the object
    keypoints: np.ndarray  # (N, 4) [x, y, size, response], original reference pixels
    descriptors: np.ndarray
    n_strongest: int  # points at scale 1 (the thesis's "200 strongest")

    @property
    def polygon(self) -> np.ndarray:
        """The reference outline (4 corners, px) that is mapped into the scene."""
        h, w = self.gray.shape
        return np.array([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]], np.float64)

    @property
    def centre(self) -> np.ndarray:
        """Centre of the object in reference pixels (the ball fills the image)."""
        h, w = self.gray.shape
        return np.array([(w - 1) / 2.0, (h - 1) / 2.0])


def _as_bgr(image, what: str) -> np.ndarray:
    if image is None or not isinstance(image, np.ndarray) or image.size == 0:
        raise ConfigError(f"{what} image is missing or empty")
    if image.ndim == 2:
        return cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    if image.ndim != 3 or image.shape[2] not in (3, 4) or min(image.shape[:2]) < 16:
        raise ConfigError(f"{what} image has shape {image.shape}; need a colour image >= 16 px")
    return image


def prepare_reference(reference_bgr: np.ndarray, cfg: VisionConfig) -> Reference:
    """Describe the reference image (BGR or BGRA; alpha marks the object) at cfg's scales."""
    img = _as_bgr(reference_bgr, "reference")
    if img.shape[2] == 4:
        mask = np.where(img[..., 3] > 127, 255, 0).astype(np.uint8)
        img = img[..., :3]
    else:
        mask = np.full(img.shape[:2], 255, np.uint8)
    gray = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_BGR2GRAY)
    if float(gray[mask > 0].std()) < 8.0:
        raise ConfigError("reference image has no usable texture (nearly uniform grey)")
    det = make_detector(cfg.detector, cfg.n_reference_points)
    all_pts, all_desc, n_first = [], [], 0
    for s in cfg.reference_scales:
        g = gray if s == 1.0 else cv2.resize(gray, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
        m = mask if s == 1.0 else cv2.resize(mask, (g.shape[1], g.shape[0]),
                                             interpolation=cv2.INTER_NEAREST)
        m = cv2.erode(m, np.ones((3, 3), np.uint8))  # no points on the outline itself
        pts, desc = _features(det, g, cfg.n_reference_points, m)
        if desc is None:
            continue
        pts[:, :3] /= s
        all_pts.append(pts)
        all_desc.append(desc)
        n_first = n_first or len(pts)
    if not all_pts or sum(len(p) for p in all_pts) < cfg.min_inliers:
        raise ConfigError(f"reference image has too few feature points for {cfg.detector}; "
                          "use a sharper, textured picture of the ball")
    return Reference(cfg.detector, gray, mask, np.concatenate(all_pts),
                     np.concatenate(all_desc), n_first)


def strongest_points(image_bgr: np.ndarray, cfg: VisionConfig) -> np.ndarray:
    """The n_scene_points strongest points of a whole image, (N, 4) [x, y, size, response]
    (what the thesis's Fig 9.9 shows)."""
    img = _as_bgr(image_bgr, "scene")[..., :3]
    gray = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_BGR2GRAY)
    return _features(make_detector(cfg.detector, cfg.n_scene_points), gray,
                     cfg.n_scene_points)[0]


@dataclass(frozen=True)
class Detection:
    """A verified detection: the counts, the transform and where the ball is in the frame."""

    detector: str
    n_reference_keypoints: int
    n_scene_keypoints: int
    n_matches: int
    n_inliers: int
    affine: tuple[tuple[float, float, float], tuple[float, float, float]]  # ref px -> scene px
    # The reference outline mapped by affine, then moved with the outline-refined centre.
    polygon_px: tuple[tuple[float, float], ...]
    bottom_left_px: tuple[float, float]
    centre_px: tuple[float, float]
    radius_px: float
    ncc: float
    region_px: tuple[int, int, int, int]  # x, y, w, h of the frame region that was searched
    time_ms: float
    reference_keypoints: np.ndarray  # (N, 4) reference px
    scene_keypoints: np.ndarray  # (M, 4) scene px
    matches: np.ndarray  # (K, 2) int: reference index, scene index
    inliers: np.ndarray  # (K,) bool


def _match(ref: Reference, desc: np.ndarray, cfg: VisionConfig) -> np.ndarray:
    """Putative matches (K, 2) [reference index, scene index] by ratio or threshold test."""
    k = cfg.knn_candidates + (1 if cfg.match_mode == "ratio" else 0)
    k = min(k, len(desc))
    if k == 0:
        return np.zeros((0, 2), int)
    knn = cv2.BFMatcher(_norm(ref.detector)).knnMatch(ref.descriptors, desc, k=k)
    limit = cfg.distance_threshold * _DESCRIPTOR_SCALE[ref.detector]
    cands = []  # (distance, reference index, scene index)
    for cand in knn:
        if cfg.match_mode == "ratio":
            if len(cand) < 2:
                continue
            last = cand[-1].distance
            cands += [(m.distance, m.queryIdx, m.trainIdx) for m in cand[:-1]
                      if m.distance < cfg.ratio_threshold * last]
        else:
            cands += [(m.distance, m.queryIdx, m.trainIdx) for m in cand if m.distance < limit]
    pairs = sorted({(r, q) for _, r, q in cands})
    return np.array(pairs, int).reshape(-1, 2)


def _ncc(ref: Reference, a: np.ndarray, gray: np.ndarray) -> float:
    """Correlation between the reference warped by a and the image, inside the object."""
    h, w = gray.shape
    warped = cv2.warpAffine(ref.gray, a, (w, h), flags=cv2.INTER_LINEAR)
    m = cv2.warpAffine(ref.mask, a, (w, h), flags=cv2.INTER_NEAREST) > 127
    m = cv2.erode(m.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    if m.sum() < 30:
        return -1.0
    x, y = warped[m].astype(np.float64), gray[m].astype(np.float64)
    x, y = x - x.mean(), y - y.mean()
    den = np.sqrt((x * x).sum() * (y * y).sum())
    return float((x * y).sum() / den) if den > 0 else -1.0


def _try_region(ref, det, gray, box, cfg, whole_frame=False):
    """Search one region (x, y, w, h) of the grey frame; a verified result dict or None."""
    x, y, w, h = box
    scale = 1.0 if whole_frame else float(np.clip(cfg.region_target_px / max(w, h), 0.5, 6.0))
    crop = gray[y:y + h, x:x + w]
    interp = cv2.INTER_CUBIC if scale > 1 else cv2.INTER_AREA
    crop = cv2.resize(crop, None, fx=scale, fy=scale, interpolation=interp)
    pts, desc = _features(det, crop, cfg.n_scene_points)
    if desc is None or len(pts) < cfg.min_inliers:
        return None
    pairs = _match(ref, desc, cfg)
    if len(pairs) < cfg.min_inliers:
        return None
    # A region was cut around one blob, so the ball must roughly fill it.
    side = max(crop.shape)
    size_range = (8.0, 2.0 * side) if whole_frame else (0.3 * side, 1.6 * side)
    a, inl = fit_transform(ref.keypoints[pairs[:, 0], :2], pts[pairs[:, 1], :2], cfg,
                           size_range, max(ref.gray.shape), np.random.default_rng(cfg.seed))
    if a is None:
        return None
    n_inl = len(np.unique(pairs[inl, 1]))  # distinct scene points: pyramid copies count once
    if n_inl < cfg.min_inliers or n_inl < cfg.min_inlier_ratio * len(np.unique(pairs[:, 1])):
        return None
    ncc = _ncc(ref, a, crop)
    if ncc < cfg.min_ncc:
        return None
    # Back to frame pixels: undo the resize, then the crop offset.
    full = a / scale
    full[:, 2] += (x, y)
    pts = pts.copy()
    pts[:, :2] = pts[:, :2] / scale + (x, y)
    pts[:, 2] /= scale
    return dict(affine=full, pts=pts, pairs=pairs, inliers=inl, n_inliers=n_inl, ncc=ncc,
                box=box)


def candidate_regions(gray: np.ndarray, cfg: VisionConfig) -> list[tuple[int, int, int, int]]:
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


def detect(reference, scene_bgr: np.ndarray, cfg: VisionConfig) -> Detection | None:
    """Find the reference object in the scene; None when it is not there (no guess).

    ``reference`` is a BGR(A) image or a ``Reference`` from ``prepare_reference`` (reuse one
    across frames: describing the reference is not per-frame work).
    """
    t0 = time.perf_counter()
    ref = reference if isinstance(reference, Reference) else prepare_reference(reference, cfg)
    if ref.detector != cfg.detector:
        raise ConfigError(f"reference was described with {ref.detector}, not {cfg.detector}")
    scene = _as_bgr(scene_bgr, "scene")[..., :3]
    gray = cv2.cvtColor(np.ascontiguousarray(scene), cv2.COLOR_BGR2GRAY)
    if float(cv2.meanStdDev(gray)[1][0, 0]) < 2.0:
        raise ConfigError("scene image has no usable texture (nearly uniform)")
    det = make_detector(cfg.detector, cfg.n_scene_points)
    boxes = candidate_regions(gray, cfg)
    if cfg.full_frame_fallback:
        boxes.append((0, 0, gray.shape[1], gray.shape[0]))
    found = None
    for box in boxes:
        whole = box == (0, 0, gray.shape[1], gray.shape[0])
        found = _try_region(ref, det, gray, box, cfg, whole_frame=whole)
        if found is not None:
            break
    if found is None:
        return None
    a = found["affine"]
    apply = lambda p: (np.c_[p, np.ones(len(p))] @ a.T)  # noqa: E731
    poly = apply(ref.polygon)
    centre = apply(ref.centre[None])[0]
    # Off the reference's side, the matched panels are foreshortened in the reference or in
    # the scene, so the true radius lies between the transform's two scale factors.
    sv = np.linalg.svd(a[:, :2], compute_uv=False)
    radius = float(np.sqrt(sv[0] * sv[1])) * max(ref.gray.shape) / 2.0
    if cfg.refine_outline:
        focal = 0.5 * gray.shape[0] / np.tan(np.radians(cfg.fov_deg) / 2.0)
        spread = float(np.sqrt(sv[0] / sv[1]))
        refined = refine_centre(gray, centre, radius, cfg.outline_search, focal,
                                radius_range=(0.85 / spread, 1.15 * spread))
        if refined is not None:
            shift = np.subtract(refined[0], centre)
            centre, radius, poly = centre + shift, refined[1], poly + shift
    # "Bottom-left" in image terms: the outline corner nearest the frame's lower-left.
    bl = poly[np.argmax(poly[:, 1] - poly[:, 0])]
    return Detection(
        detector=cfg.detector, n_reference_keypoints=len(ref.keypoints),
        n_scene_keypoints=len(found["pts"]), n_matches=len(found["pairs"]),
        n_inliers=found["n_inliers"],
        affine=tuple(tuple(float(v) for v in row) for row in a),
        polygon_px=tuple((float(x), float(y)) for x, y in poly),
        bottom_left_px=(float(bl[0]), float(bl[1])), centre_px=(float(centre[0]), float(centre[1])),
        radius_px=radius, ncc=found["ncc"], region_px=tuple(int(v) for v in found["box"]),
        time_ms=(time.perf_counter() - t0) * 1000.0, reference_keypoints=ref.keypoints,
        scene_keypoints=found["pts"], matches=found["pairs"], inliers=found["inliers"])

