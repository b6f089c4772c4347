"""PNG files encoded on worker threads while the caller goes on drawing, written when done.

A 6000x4000 photo's sighting has five PNGs of 9.4 Mpx in all (the scene and Figs 9.8-9.11 at
1280 px), which took 0.45 s to encode one after the other: OpenCV lets go of the GIL while it
encodes, so two cores encode two at a time while the next figure is drawn.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from biped_cli.vision.drawing import encode_png, save_png


class PngWriter:
    """PNG files encoded on worker threads as they are handed over, and written, each
    atomically, by the caller's thread when the ``with`` block ends without an error; after
    an error nothing is written (every started encode ends first)."""

    def __init__(self, workers: int | None = None):
        self._pool = ThreadPoolExecutor(max_workers=workers or min(4, os.cpu_count() or 1))
        self._jobs: list = []

    def add(self, path: Path, image: np.ndarray) -> Path:
        """Start encoding ``image`` for ``path`` (the image must not change meanwhile)."""
        path = Path(path)
        self._jobs.append((path, self._pool.submit(encode_png, path, image)))
        return path

    def __enter__(self) -> PngWriter:
        return self

    def __exit__(self, kind, error, trace) -> None:
        try:
            if kind is None:
                for path, job in self._jobs:
                    save_png(path, job.result())
        finally:  # every started encode ends before the caller removes its folder
            self._pool.shutdown(wait=True, cancel_futures=True)
