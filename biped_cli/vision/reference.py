"""The reference image of the ball, described once: features over a small pyramid."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.vision.detectors import features, make_detector


@dataclass(frozen=True)
class Reference:
    """A reference image described once; keypoints in original reference pixels."""

    detector: str
    gray: np.ndarray
    mask: np.ndarray  # uint8, 255 on the object
    keypoints: np.ndarray  # (N, 5) [x, y, size, response, angle_deg], every pyramid scale
    descriptors: np.ndarray
    scales: tuple[float, ...]  # the pyramid scales the keypoints were found at
    # Views of the ball from other directions, synthesised from the reference (see
    # tilted_view): views[0] is (gray, mask) itself; view_of[i] is keypoint i's view.
    views: tuple[tuple[np.ndarray, np.ndarray], ...] = ()
    view_of: np.ndarray | None = None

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

    @property
    def radius(self) -> float:
        """Radius of the object in reference pixels (half the image side)."""
        return max(self.gray.shape) / 2.0


def as_bgr(image, what: str) -> np.ndarray:
    """A BGR(A) view of an image; ConfigError when it is missing, empty or too small."""
    if image is None or not isinstance(image, np.ndarray) or image.size == 0:
        raise ConfigError(f"{what} image is missing or empty")
    if image.ndim == 2:
        return cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    if image.ndim != 3 or image.shape[2] not in (3, 4) or min(image.shape[:2]) < 16:
        raise ConfigError(f"{what} image has shape {image.shape}; need a colour image >= 16 px")
    return image


def prepare_reference(reference_bgr: np.ndarray, cfg: VisionConfig) -> Reference:
    """Describe the reference image (BGR or BGRA; alpha marks the object) at cfg's scales."""
    img = as_bgr(reference_bgr, "reference")
    if img.shape[2] == 4:
        mask = np.where(img[..., 3] > 127, 255, 0).astype(np.uint8)
        img = img[..., :3]
    else:
        mask = np.full(img.shape[:2], 255, np.uint8)
    gray = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_BGR2GRAY)
    if float(gray[mask > 0].std()) < 8.0:
        raise ConfigError("reference image has no usable texture (nearly uniform grey)")
    det = make_detector(cfg.detector, cfg.n_reference_points)
    views = [(gray, mask)] + [tilted_view(gray, mask, cfg.view_tilt_deg, d)
                              for d in cfg.view_directions_deg]
    all_pts, all_desc, scales, view_of = [], [], [], []
    for v, (vg, vm) in enumerate(views):
        for s in (cfg.reference_scales if v == 0 else cfg.view_scales):
            pts, desc = _describe(det, vg, vm, s, cfg.n_reference_points)
            if desc is None:
                continue
            all_pts.append(pts)
            all_desc.append(desc)
            view_of.append(np.full(len(pts), v))
            if v == 0:
                scales.append(float(s))
    if not all_pts or sum(len(p) for p in all_pts) < cfg.min_inliers:
        raise ConfigError(f"reference image has too few feature points for {cfg.detector}; "
                          "use a sharper, textured picture of the ball")
    return Reference(cfg.detector, gray, mask, np.concatenate(all_pts),
                     np.concatenate(all_desc), tuple(scales), tuple(views),
                     np.concatenate(view_of))


def _describe(det, gray: np.ndarray, mask: np.ndarray, s: float, n: int):
    """Points (in unscaled px) and descriptors of one view at scale s."""
    g = gray if s == 1.0 else cv2.resize(gray, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
    m = mask if s == 1.0 else cv2.resize(mask, (g.shape[1], g.shape[0]),
                                         interpolation=cv2.INTER_NEAREST)
    m = cv2.erode(m, np.ones((3, 3), np.uint8))  # no points on the outline itself
    pts, desc = features(det, g, n, m)
    if desc is not None:
        pts[:, :3] /= s
    return pts, desc


def tilted_view(gray: np.ndarray, mask: np.ndarray, tilt_deg: float, direction_deg: float):
    """The ball seen from tilt_deg off the reference's line of sight, towards direction_deg
    (image angle, x right, y down): (gray, mask) of the same size.

    The reference shows a sphere filling the image; each pixel of the new view is a point of
    the sphere, rotated back to where the reference saw it and sampled there (orthographic:
    the reference is rendered from 8 radii). What the reference did not see, and its grazing
    rim (foreshortened past use), is left out of the mask.
    """
    h, w = gray.shape
    r, cx, cy = max(h, w) / 2.0, (w - 1) / 2.0, (h - 1) / 2.0
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    u, v = (xx - cx) / r, (yy - cy) / r
    zz = np.sqrt(np.maximum(1.0 - u * u - v * v, 0.0))
    t, d = np.radians(tilt_deg), np.radians(direction_deg)
    axis = np.array([-np.sin(d), np.cos(d), 0.0])  # in the image plane, across the direction
    rot = cv2.Rodrigues(axis * t)[0]  # takes the new view's points back to the reference's
    p = np.stack([u, v, zz], -1) @ rot.T
    seen = (u * u + v * v < 1.0) & (p[..., 2] > 0.2)
    mx, my = (cx + r * p[..., 0]).astype(np.float32), (cy + r * p[..., 1]).astype(np.float32)
    g = cv2.remap(gray, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    m = cv2.remap(mask, mx, my, cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT)
    return g, np.where(seen & (m > 127), 255, 0).astype(np.uint8)
