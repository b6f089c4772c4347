"""Undoing a walking camera's motion blur (biped_cli.vision.deblur): the kernel, the blur's
direction estimated from the blurred image, and the Wiener filter bringing the sharp image
back (what it adds to detection is measured by benchmarks/bench_vision_balls.py)."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.vision.deblur import blur_angle, deblurred_regions, line_kernel, wiener

CFG = VisionConfig()


def _texture(seed: int = 3, size: int = 96) -> np.ndarray:
    """Blobs of every direction (no direction of its own), 0-255."""
    rng = np.random.default_rng(seed)
    noise = cv2.GaussianBlur(rng.normal(0, 1, (size, size)).astype(np.float32), (0, 0), 1.5)
    return cv2.normalize(noise, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


@pytest.mark.parametrize("angle_deg", [0.0, 30.0, 75.0, 120.0, 160.0])
def test_kernel_is_a_normalised_line_of_that_direction(angle_deg):
    k = line_kernel(7.0, np.radians(angle_deg))
    assert k.shape == (7, 7) and k.sum() == pytest.approx(1.0, abs=1e-5)
    ys, xs = np.nonzero(k > 0.05 * k.max())
    # The kernel's mass lies along the line: its second moment's major axis is the angle.
    cov = np.cov(np.c_[xs - 3, ys - 3].T, aweights=k[ys, xs])
    major = 0.5 * np.degrees(np.arctan2(2 * cov[0, 1], cov[0, 0] - cov[1, 1])) % 180
    assert min(abs(major - angle_deg), 180 - abs(major - angle_deg)) < 12


@pytest.mark.parametrize("angle_deg", [0.0, 45.0, 100.0, 150.0])
def test_blur_direction_is_found_from_the_blurred_image(angle_deg):
    blurred = cv2.filter2D(_texture(), -1, line_kernel(9.0, np.radians(angle_deg)))
    got = np.degrees(blur_angle(blurred[10:-10, 10:-10])) % 180
    assert min(abs(got - angle_deg), 180 - abs(got - angle_deg)) < 15


def test_wiener_brings_the_sharp_image_back():
    sharp = _texture()
    k = line_kernel(7.0, np.radians(30.0))
    # Blurred as if periodic (the filter's own assumption): pad by wrapping, then cut back.
    blurred = cv2.filter2D(np.pad(sharp, 8, mode="wrap"), -1, k)[8:-8, 8:-8]
    inner = np.s_[8:-8, 8:-8]
    before = np.abs(blurred.astype(float) - sharp)[inner].mean()
    after = np.abs(wiener(blurred, k, 0.002).astype(float) - sharp)[inner].mean()
    assert after < 0.5 * before


def test_only_the_box_is_changed_once_per_length():
    gray = _texture(size=128)
    box = (30, 40, 50, 40)
    outs = list(deblurred_regions(gray, box, (3.0, 5.0), 0.02))
    assert len(outs) == 2
    for out in outs:
        assert out.shape == gray.shape
        outside = np.ones(gray.shape, bool)
        outside[40:80, 30:80] = False
        assert np.array_equal(out[outside], gray[outside])
    assert list(deblurred_regions(gray, box, (), 0.02)) == []


def test_config_turns_it_off_and_rejects_bad_values():
    assert CFG.deblur_lengths_px and not replace(CFG, deblur_lengths_px=()).validate()
    problems = replace(CFG, deblur_lengths_px=(0.5,), deblur_nsr=0.0).validate()
    assert any("deblur_lengths_px" in p for p in problems)
    assert any("deblur_nsr" in p for p in problems)
