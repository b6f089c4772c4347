"""Find the soccer ball in a camera frame by feature matching (thesis 6.4.1, 9.2).

The thesis pipeline — strongest points in reference and scene, descriptors, putative matches,
a robust affine fit, the reference outline mapped into the scene — runs here as:

1. The frame is scaled down to at most ``work_max_px`` on its longer side (a bounded time for
   a photo of any size); everything below is in those work pixels until the answer is scaled
   back.
2. The reference is described once at several scales, with views of the ball from other
   sides synthesised from it (``biped_cli.vision.reference``).
3. The whole frame's ``frame_points`` strongest points are matched to the reference, and the
   matches vote for ball centres and sizes (``biped_cli.vision.candidates``): the reference's
   own points first, then, unless its first peak verified as the reference's side, the
   synthesised views' too. At each vote peak, strongest first, the transform is fitted on the
   peak's own matches and verified (``biped_cli.vision.matching``); failing that, the peak's
   region is described afresh, resized so the ball is ``region_target_px`` wide, and verified.
4. Then the high-contrast blobs and the centre-surround contrast peaks are searched the same
   way (small far balls that the whole frame's points miss), and then the frame at the other
   ``search_scales``. A small blob whose region verifies on the reference's own points at a
   trusted correlation is taken before the synthesised views are matched at all (the quick
   look, as for the first vote peak). Last, each small region searched is searched again with
   a motion blur undone (``biped_cli.vision.deblur``).
5. The centre is refined on the ball's outline — on a colour model of the ball against its
   ground (``biped_cli.vision.ballmask``), else on grey-level edges
   (``biped_cli.vision.silhouette``) — since the reference shows one side of the ball and the
   scene may show another; the radius is measured on the outline (sub-pixel), which ranging
   by apparent size needs.

The first candidate that verifies is the answer; if none does, the answer is None.
"""

# size: the thesis pipeline in one place; its split into candidates and matching is under way

from __future__ import annotations

import time
from dataclasses import dataclass

import cv2
import numpy as np

from biped_cli.assets import asset_path
from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.vision.ballmask import refine_on_colour, work_map
from biped_cli.vision.candidates import contrast_blobs, contrast_peaks, vote_candidates
from biped_cli.vision.detectors import available_detectors, features, make_detector
from biped_cli.vision.matching import match, search_region, verify
from biped_cli.vision.placer import PLACER_FILES, load_placer, replace_centre
from biped_cli.vision.reference import Reference, as_bgr, prepare_reference
from biped_cli.vision.silhouette import outline_radius, refine_centre

__all__ = ["Detection", "Reference", "available_detectors", "detect", "make_detector",
           "prepare_reference", "strongest_points", "work_image"]


@dataclass(frozen=True)
class Detection:
    """A verified detection: the counts, the transform and where the ball is in the frame."""

    detector: str
    n_reference_keypoints: int  # every reference point, all pyramid scales
    n_scene_keypoints: int  # the scene points the detection was fitted on (see search)
    n_matches: int
    n_inliers: int
    affine: tuple[tuple[float, float, float], tuple[float, float, float]]  # ref px -> scene px
    # The reference outline mapped by affine, then moved with the outline-refined centre.
    polygon_px: tuple[tuple[float, float], ...]
    bottom_left_px: tuple[float, float]
    centre_px: tuple[float, float]
    radius_px: float
    ncc: float
    region_px: tuple[int, int, int, int]  # x, y, w, h of the frame region of the ball
    search: str  # which candidate verified, and on which points (see _search)
    work_scale: float  # work pixels per frame pixel
    time_ms: float
    reference_keypoints: np.ndarray  # (N, 5) reference px
    scene_keypoints: np.ndarray  # (M, 5) scene px
    matches: np.ndarray  # (K, 2) int: reference index, scene index
    inliers: np.ndarray  # (K,) bool
    radius_source: str = "transform"  # "outline": measured on the outline (see detect)
    view: int = 0  # which view of the reference verified (0: the reference itself)
    centre_source: str = "transform"  # or "colour outline", "grey outline", "learned placer"


def work_image(scene_bgr: np.ndarray, cfg: VisionConfig) -> tuple[np.ndarray, float]:
    """The grey frame scaled so its longer side is at most work_max_px, and that scale."""
    scene = as_bgr(scene_bgr, "scene")[..., :3]
    f = min(1.0, cfg.work_max_px / max(scene.shape[:2]))
    if f < 1.0:  # shrink first: cheaper than converting a large photo to grey
        k = int(1.0 / f) // 2 * 2  # an even whole factor first: OpenCV's fast area path
        if k >= 4:
            scene = cv2.resize(scene, (scene.shape[1] // k, scene.shape[0] // k),
                               interpolation=cv2.INTER_AREA)
        size = (max(1, round(scene_bgr.shape[1] * f)), max(1, round(scene_bgr.shape[0] * f)))
        scene = cv2.resize(scene, size, interpolation=cv2.INTER_AREA)
    return cv2.cvtColor(np.ascontiguousarray(scene), cv2.COLOR_BGR2GRAY), f


def strongest_points(image_bgr: np.ndarray, cfg: VisionConfig) -> np.ndarray:
    """The whole frame's frame_points strongest points, (N, 5) in frame px: the points the
    match votes start from."""
    gray, f = work_image(image_bgr, cfg)
    pts = features(make_detector(cfg.detector, cfg.frame_points), gray, cfg.frame_points)[0]
    pts[:, :3] /= f
    return pts


def _search(ref: Reference, gray: np.ndarray, cfg: VisionConfig):
    """The first verified candidate in the work frame: (result dict, box, how) or None.

    The frame is searched at its work size, then, while nothing verifies, at each
    ``search_scales`` entry (vote candidates only): a large or close ball on fine texture
    (grass, gravel, carpet) loses the frame's strongest points to the texture, which a
    half-size copy averages away while the ball's panels stay; a small, blurred ball has too
    few points at the work size, which a double-size copy gives it."""
    large: list = []  # the work size's large regions, searched last (large_regions)
    found = _search_scale(ref, gray, cfg, blobs=True, large=large)
    for scale in cfg.search_scales:
        if found is not None:
            break
        small = cv2.resize(gray, None, fx=scale, fy=scale,
                           interpolation=cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR)
        found = _search_scale(ref, small, cfg, blobs=False, scale=scale)
        if found is not None:
            res, box, how = found
            res = dict(res, affine=res["affine"] / scale, pts=res["pts"].copy())
            res["pts"][:, :3] /= scale
            found = res, tuple(int(round(v / scale)) for v in box), f"{how}, at {scale:g} scale"
    # Last, the large regions described afresh: a large vote peak's (on gravel or a star
    # field the texture takes the frame's strongest points), then the widest contrast
    # peaks', at the retry's bar. After every other search, so that no ball found without
    # them changes (inline, a close tumbled ball verified at the trusted correlation kept
    # the transform's centre, 0.17 R off, and a wide peak inside a 137 px ball fitted a
    # chance pattern, where the half-size copy placed both right).
    for box in large if found is None else ():
        got = search_region(ref, make_detector(cfg.detector, cfg.n_scene_points), gray, box,
                            cfg, strict=True)
        if got is not None:
            return got, box, "large region, described afresh"
    return found


def _search_scale(ref: Reference, gray: np.ndarray, cfg: VisionConfig, blobs: bool,
                  large: list | None = None, scale: float = 1.0):
    """The first verified candidate in this copy of the frame, or None; the boxes of the
    large vote peaks that did not verify on the whole frame's points, and of the widest
    contrast peaks, go to ``large``."""
    pts, desc = features(make_detector(cfg.detector, cfg.frame_points), gray, cfg.frame_points)
    if desc is None:
        desc, pts = np.zeros((0, 32), np.uint8), np.zeros((0, 5))
    h, w = gray.shape
    # The reference's own points first: a ball showing the reference's side verifies at the
    # first vote peak, and the synthesised views need not be matched at all.
    pairs = match(ref, desc, cfg, "own")
    first = vote_candidates(ref, pts, pairs, gray.shape, cfg, 1)  # the first peak only
    for cand in first:
        found = verify(ref, pts, cand.pairs, gray, cfg, (1.2 * cand.radius_px,
                                                         3.4 * cand.radius_px))
        if found is not None and found["ncc"] >= cfg.trusted_ncc:
            return found, _clip(cand.box, w, h), "vote peak, whole-frame points"
    region_det = make_detector(cfg.detector, cfg.n_scene_points)
    small = 2.6 * cfg.region_max_radius_px  # widest region worth describing afresh
    wider = small * max(1.0, scale if cfg.region_px_at_scale else 1.0)  # as wide in work px
    blob_boxes = contrast_blobs(gray, cfg) if blobs else []
    found = _quick_look(ref, region_det, gray, cfg, blob_boxes, small)
    if found is not None:
        return found
    pairs = np.concatenate([pairs, match(ref, desc, cfg, "synthesised")])
    tried, searched = [], []
    for cand in vote_candidates(ref, pts, pairs, gray.shape, cfg):
        r = cand.radius_px
        box = _clip(cand.box, w, h)
        # A small candidate has too few whole-frame points to tell the views apart: its
        # region, described afresh below, is fitted on every view.
        found = verify(ref, pts, cand.pairs, gray, cfg, (1.2 * r, 3.4 * r),
                       views=1 if max(box[2:]) <= small else None)
        if found is not None:
            return found, box, "vote peak, whole-frame points"
        if max(box[2:]) <= wider:
            # a 2x copy's peak wider than small at the retry's bar (a checker passed the first)
            found = search_region(ref, region_det, gray, box, cfg, strict=max(box[2:]) > small)
            if found is not None:
                return found, box, "vote peak, region described afresh"
            tried.append(cand)
            searched.append(box)
        elif large is not None and cfg.large_regions:
            large.append(box)  # searched last (see _search)
    for box, peak in _region_candidates(gray, cfg, blob_boxes) if blobs else ():
        x, y, bw, bh = box
        centre = np.array([x + bw / 2.0, y + bh / 2.0])
        if max(bw, bh) > small and peak and large is not None and cfg.large_regions:
            large.append(box)  # the widest peaks' margin makes them large: searched last
            continue
        if max(bw, bh) > small or any(
                np.hypot(*(centre - c.centre_px)) < 0.5 * c.radius_px
                and 0.5 < max(bw, bh) / (2.6 * c.radius_px) < 2.0 for c in tried):
            continue  # too big to need it, or searched already as a vote candidate
        found = search_region(ref, region_det, gray, box, cfg)
        if found is not None:
            return found, box, "contrast blob, region described afresh"
        searched += [box] if max(bw, bh) <= small else []
    return _deblurred(ref, region_det, gray, cfg, searched)


def _quick_look(ref: Reference, det, gray: np.ndarray, cfg: VisionConfig, blob_boxes,
                small: float):
    """Like the first vote peak, a small ball showing the reference's side is a contrast blob
    whose region verifies on the reference's own points alone, at a trusted correlation:
    (result, box, how) or None."""
    for box in blob_boxes:
        if max(box[2:]) <= small:
            found = search_region(ref, det, gray, box, cfg, own_only=True)
            if found is not None and found["ncc"] >= cfg.trusted_ncc:
                return found, box, "contrast blob, region described afresh"
    return None


def _deblurred(ref: Reference, det, gray: np.ndarray, cfg: VisionConfig, boxes):
    """Last, every small region searched, with a motion blur undone (a blurred ball)."""
    for box in boxes if cfg.deblur_lengths_px else ():
        found = search_region(ref, det, gray, box, cfg, deblur=True)
        if found is not None:
            return found, box, "region deblurred"
    return None


def _region_candidates(gray: np.ndarray, cfg: VisionConfig, blob_boxes):
    """The contrast blobs, then (only if none verified) the contrast peaks, as (box, is a
    peak)."""
    yield from ((box, False) for box in blob_boxes)
    yield from ((box, True) for box in contrast_peaks(gray, cfg))


def _clip(box, w: int, h: int) -> tuple[int, int, int, int]:
    x, y, bw, bh = box
    x0, y0 = max(0, x), max(0, y)
    return x0, y0, max(1, min(x + bw, w) - x0), max(1, min(y + bh, h) - y0)


def detect(reference, scene_bgr: np.ndarray, cfg: VisionConfig) -> Detection | None:
    """Find the reference object in the scene; None when it is not there (no guess).

    ``reference`` is a BGR(A) image or a ``Reference`` from ``prepare_reference`` (reuse one
    across frames: describing the reference is not per-frame work).
    """
    t0 = time.perf_counter()
    ref = reference if isinstance(reference, Reference) else prepare_reference(reference, cfg)
    if ref.detector != cfg.detector:
        raise ConfigError(f"reference was described with {ref.detector}, not {cfg.detector}")
    gray, f = work_image(scene_bgr, cfg)
    if float(cv2.meanStdDev(gray)[1][0, 0]) < 2.0:
        raise ConfigError("scene image has no usable texture (nearly uniform)")
    result = _search(ref, gray, cfg)
    if result is None:
        return None
    found, box, how = result
    a = found["affine"]
    apply = lambda p: (np.c_[p, np.ones(len(p))] @ a.T)  # noqa: E731
    poly, centre = apply(ref.polygon), apply(ref.centre[None])[0]
    # Off the reference's side, the matched panels are foreshortened in the reference or in
    # the scene, so the true radius lies between the transform's two scale factors.
    sv = np.linalg.svd(a[:, :2], compute_uv=False)
    radius = float(np.sqrt(sv[0] * sv[1])) * ref.radius
    centre, radius, source, placed = _place(found, centre, radius, sv, gray, scene_bgr, f, cfg)
    poly = poly + (centre - apply(ref.centre[None])[0])
    # Back to frame pixels.
    a, poly, centre, radius = a / f, poly / f, centre / f, radius / f
    pts = found["pts"].copy()
    pts[:, :3] /= f
    # "Bottom-left" in image terms: the outline corner nearest the frame's lower-left.
    bl = poly[np.argmax(poly[:, 1] - poly[:, 0])]
    return Detection(
        detector=cfg.detector, n_reference_keypoints=len(ref.keypoints),
        n_scene_keypoints=len(pts), n_matches=len(found["pairs"]),
        n_inliers=found["n_inliers"],
        affine=tuple(tuple(float(v) for v in row) for row in a),
        polygon_px=tuple((float(x), float(y)) for x, y in poly),
        bottom_left_px=(float(bl[0]), float(bl[1])), centre_px=(float(centre[0]), float(centre[1])),
        radius_px=radius, ncc=found["ncc"], region_px=tuple(int(round(v / f)) for v in box),
        search=how, work_scale=f, time_ms=(time.perf_counter() - t0) * 1000.0,
        reference_keypoints=ref.keypoints, scene_keypoints=pts, matches=found["pairs"],
        inliers=found["inliers"], radius_source=source, view=found.get("view", 0),
        centre_source=placed)


def _place(found: dict, centre, radius: float, sv, gray, scene_bgr, f: float,
           cfg: VisionConfig):
    """The ball's centre and radius (work px) from its outline near the fitted ones, with
    where each came from: (centre, radius, radius source, centre source)."""
    placed = "transform"
    # A warped reference that correlates this well shows the reference's side: its fitted
    # centre is right, and an outline search could only be misled by round edges nearby. A
    # synthesised view is never trusted so: it shows the ball from the nearest of a few
    # directions only.
    if cfg.refine_outline and (found["ncc"] < cfg.trusted_ncc or found.get("view", 0) > 0):
        inl = found["pairs"][found["inliers"]]
        focal = 0.5 * gray.shape[0] / np.tan(np.radians(cfg.fov_deg) / 2.0)
        spread = float(np.sqrt(sv[0] / sv[1]))
        rr = (cfg.outline_min_radius / spread, 1.15 * spread)
        inside = found["pts"][inl[:, 1], :2]
        fitted = (np.asarray(centre), radius)
        refined, frame = None, as_bgr(scene_bgr, "scene")
        # The colour model about the fit, learnt once for the outline and the learned placer
        # (False: it cannot be learnt here).
        got = work_map(frame, f, centre, radius, inside) or False \
            if cfg.outline_cue == "colour" or cfg.learned_placer else None
        if cfg.outline_cue == "colour":
            refined = refine_on_colour(frame, f, centre, radius, cfg.outline_search, rr, inside,
                                       disc_fallback=found["ncc"] < cfg.disc_fallback_ncc,
                                       got=got, focal_px=focal if cfg.outline_ellipse else None)
            placed = "colour outline"
        if refined is None:
            refined = refine_centre(gray, centre, radius, cfg.outline_search, focal,
                                    radius_range=rr, inside_px=inside)
            placed = "grey outline"
        if refined is None:
            placed = "transform"
        else:
            centre, radius = np.asarray(refined[0]), refined[1]
        learned = _learned(fitted, (centre, radius), inside, frame, f, cfg, got,
                           (found["ncc"], found.get("view", 0)))
        if learned is not None:
            (centre, radius), placed = learned, "learned placer"
    # The transform's scale is that of the matched panels, which perspective makes a few %
    # off the outline's; ranging by size needs the outline's own across-radius.
    focal = 0.5 * gray.shape[0] / np.tan(np.radians(cfg.fov_deg) / 2.0)
    measured = outline_radius(gray, centre, radius, focal) if cfg.measure_outline else None
    source = "transform"
    if measured is not None and abs(measured / radius - 1.0) < cfg.outline_radius_tolerance:
        radius, source = measured, "outline"
    return centre, radius, source, placed


def _learned(fitted, placed, inside, frame, f: float, cfg: VisionConfig, got, quality):
    """The learned placer's circle (work px) where it clearly beats the outline's, else None
    (also when no placer is shipped)."""
    placer = load_placer(str(asset_path(PLACER_FILES[cfg.placer_model]))) \
        if cfg.learned_placer else None
    if placer is None:
        return None
    return replace_centre(placer, frame, f, fitted, placed, inside, cfg.outline_search,
                          cfg.placer_margin, got, quality, (cfg.placer_min_radius, 1.15))
