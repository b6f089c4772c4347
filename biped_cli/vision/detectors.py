"""Feature detectors by name, built from the one table in ``biped_cli.config.vision.DETECTORS``.

Adding a detector means adding its entry there; nothing here names a detector.
"""

from __future__ import annotations

import cv2
import numpy as np

from biped_cli.config.vision import DETECTORS
from biped_cli.errors import ConfigError


def _factory(name: str):
    """The OpenCV factory of a detector, or None when this build lacks it."""
    obj = cv2
    for part in DETECTORS[name]["factory"].split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            return None
    return obj


def available_detectors() -> tuple[str, ...]:
    """Detector names this OpenCV build supports."""
    return tuple(name for name in DETECTORS if _factory(name) is not None)


def make_detector(name: str, n_points: int):
    """An OpenCV Feature2D keeping about the n_points strongest points (cf. find_obj.py)."""
    if name not in DETECTORS:
        raise ConfigError(f"unknown detector {name!r} (vision.detector); use one of "
                          f"{', '.join(available_detectors())}")
    factory, spec = _factory(name), DETECTORS[name]
    if factory is None:
        raise ConfigError(f"detector {name!r} needs cv2.{spec['factory']}, which this OpenCV "
                          f"build lacks (non-free contrib); use one of "
                          f"{', '.join(available_detectors())}")
    params = dict(spec["params"])
    if spec["points_arg"]:
        params[spec["points_arg"]] = int(n_points)
    return factory(**params)


def norm(name: str) -> int:
    """The OpenCV norm that compares the detector's descriptors."""
    return cv2.NORM_HAMMING if DETECTORS[name]["norm"] == "hamming" else cv2.NORM_L2


def descriptor_scale(name: str) -> float:
    """Typical size of the detector's descriptor distances (threshold matching)."""
    return float(DETECTORS[name]["descriptor_scale"])


def features(detector, gray: np.ndarray, n_points: int, mask=None):
    """The n_points strongest keypoints as an (N, 5) array [x, y, size, response, angle_deg]
    and their descriptors (None when there are none)."""
    kps, desc = detector.detectAndCompute(gray, mask)
    if desc is None or not kps:
        return np.zeros((0, 5), np.float32), None
    # One pass over the keypoints (their attributes are slow to reach from Python), then the
    # strongest first; float64 so the order is that of the responses as Python floats.
    every = np.array([(*k.pt, k.size, k.response, k.angle) for k in kps], np.float64)
    order = np.argsort(-every[:, 3])[:n_points]  # SURF has no point limit
    return every[order].astype(np.float32), desc[order]
