"""Reading the images of a detection run: the reference and a scene photo of any size."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from biped_cli.errors import ConfigError

__all__ = ["read_image", "read_scene"]


def read_image(path: Path, what: str) -> np.ndarray:
    """An image file as BGR(A); ConfigError if it is missing or unreadable."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{what} image {path} does not exist")
    if not path.is_file():  # a folder, a device (/dev/zero), a FIFO: reading could hang
        raise ConfigError(f"{what} image {path} is not a regular file")
    image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if image is None or image.size == 0:
        raise ConfigError(f"{what} image {path} cannot be read as an image")
    if image.dtype != np.uint8:
        image = cv2.convertScaleAbs(image, alpha=255.0 / max(float(image.max()), 1.0))
    return image


def read_scene(path: Path, need_px: int) -> tuple[np.ndarray, tuple[int, int]]:
    """A scene photo and its full size (w, h). A JPEG much larger than need_px (longer side)
    is decoded at 1/2, 1/4 or 1/8 size in the decoder itself (detection and figures use no
    more): a 6000x4000 photo decodes in a third of the time."""
    size = _jpeg_size(Path(path))
    k = next((k for k in (8, 4, 2) if size and max(size) / k >= need_px), 1)
    if k == 1:
        image = read_image(path, "scene")
        return image, (image.shape[1], image.shape[0])
    flag = {2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4,
            8: cv2.IMREAD_REDUCED_COLOR_8}[k]
    image = cv2.imread(str(path), flag | cv2.IMREAD_IGNORE_ORIENTATION)  # as read_image
    if image is None or abs(image.shape[1] * k - size[0]) > k or \
            abs(image.shape[0] * k - size[1]) > k:  # not what the header said: read it whole
        image = read_image(path, "scene")
        return image, (image.shape[1], image.shape[0])
    return image, size


def _jpeg_size(path: Path) -> tuple[int, int] | None:
    """(w, h) from a JPEG's frame header, or None (not a JPEG, or not a readable file)."""
    try:
        if not path.is_file():
            return None
        with path.open("rb") as fh:
            data = fh.read(1 << 16)
    except OSError:
        return None
    if data[:2] != b"\xff\xd8":
        return None
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            return None
        marker, length = data[i + 1], int.from_bytes(data[i + 2:i + 4], "big")
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):  # a frame header
            h, w = int.from_bytes(data[i + 5:i + 7], "big"), int.from_bytes(data[i + 7:i + 9],
                                                                              "big")
            return (w, h) if w and h else None
        i += 2 + length
    return None
