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
    all_pts, all_desc, scales = [], [], []
    for s in cfg.reference_scales:
        g = gray if s == 1.0 else cv2.resize(gray, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
        m = mask if s == 1.0 else cv2.resize(mask, (g.shape[1], g.shape[0]),
                                             interpolation=cv2.INTER_NEAREST)
        m = cv2.erode(m, np.ones((3, 3), np.uint8))  # no points on the outline itself
        pts, desc = features(det, g, cfg.n_reference_points, m)
        if desc is None:
            continue
        pts[:, :3] /= s
        all_pts.append(pts)
        all_desc.append(desc)
        scales.append(float(s))
    if not all_pts or sum(len(p) for p in all_pts) < cfg.min_inliers:
        raise ConfigError(f"reference image has too few feature points for {cfg.detector}; "
                          "use a sharper, textured picture of the ball")
    return Reference(cfg.detector, gray, mask, np.concatenate(all_pts),
                     np.concatenate(all_desc), tuple(scales))
