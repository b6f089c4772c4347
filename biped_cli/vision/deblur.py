"""Undoing a walking camera's motion blur on a small candidate region (issue 19).

A small ball smeared by a few pixels along one line keeps no corners that ORB can match to
the sharp reference, at any upscaling: the candidate is there, its points are not the
ball's. The blur is a line kernel; its direction is the one along which the region's grey
levels change least (the smallest eigenvector of the region's gradient structure tensor),
and its length is unknown, so a few lengths are tried. Each is undone by a Wiener filter
(frequency domain, a constant noise-to-signal ratio) on the region with a margin; the
deblurred region is then searched as any other, so feature matching still says whether a
ball is there.
"""

from __future__ import annotations

import cv2
import numpy as np


def blur_angle(gray: np.ndarray) -> float:
    """The direction (rad, image x right, y down) along which the region is smoothest."""
    g = gray.astype(np.float32)
    gx, gy = cv2.Sobel(g, cv2.CV_32F, 1, 0), cv2.Sobel(g, cv2.CV_32F, 0, 1)
    jxx, jyy, jxy = float((gx * gx).mean()), float((gy * gy).mean()), float((gx * gy).mean())
    # The structure tensor's major axis is across the blur; the blur runs along the minor.
    return 0.5 * float(np.arctan2(2.0 * jxy, jxx - jyy)) + 0.5 * np.pi


def line_kernel(length_px: float, angle_rad: float) -> np.ndarray:
    """A normalised anti-aliased line of that length and direction (a motion-blur kernel)."""
    k = int(np.ceil(length_px)) | 1
    ker = np.zeros((k, k), np.float32)
    c, dx, dy = (k - 1) / 2.0, 0.5 * length_px * np.cos(angle_rad), 0.5 * length_px * np.sin(
        angle_rad)
    cv2.line(ker, (int(round(c - dx)), int(round(c - dy))), (int(round(c + dx)),
                                                              int(round(c + dy))), 1.0, 1,
             cv2.LINE_AA)
    return ker / ker.sum()


def wiener(gray: np.ndarray, kernel: np.ndarray, nsr: float) -> np.ndarray:
    """The image with the blur kernel undone by a Wiener filter (uint8, same size)."""
    h, w = gray.shape
    kh, kw = kernel.shape
    psf = np.zeros((h, w), np.float32)
    psf[:kh, :kw] = kernel
    psf = np.roll(psf, (-(kh // 2), -(kw // 2)), (0, 1))
    f, k = np.fft.rfft2(gray.astype(np.float32)), np.fft.rfft2(psf)
    out = np.fft.irfft2(f * np.conj(k) / (np.abs(k) ** 2 + nsr), s=(h, w))
    return np.clip(out, 0, 255).astype(np.uint8)


def deblurred_regions(gray: np.ndarray, box, lengths_px, nsr: float, margin_px: int = 12):
    """For each blur length, a copy of the frame with the box (x, y, w, h) deblurred.

    The region is filtered with a margin (the filter wraps around at the region's edges) and
    only the box is written back; the direction is estimated once, on the region."""
    x, y, w, h = box
    H, W = gray.shape
    x0, y0 = max(0, x - margin_px), max(0, y - margin_px)
    x1, y1 = min(W, x + w + margin_px), min(H, y + h + margin_px)
    region = gray[y0:y1, x0:x1]
    angle = blur_angle(region)
    for length in lengths_px:
        sharp = wiener(region, line_kernel(length, angle), nsr)
        out = gray.copy()
        out[y:y + h, x:x + w] = sharp[y - y0:y - y0 + h, x - x0:x - x0 + w]
        yield out
