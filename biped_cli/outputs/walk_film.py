"""``walk.gif``: the walk from the side and as the torso camera saw it, frame by frame.

The frames are rendered headless during the walk (``locomotion.walking.Watch``); this module
only lays them side by side with a caption strip (time, guide, trajectory) and writes the
animated GIF with Pillow, atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from biped_cli.atomic import atomic_path

WALK_GIF = "walk.gif"
CAPTION_PX = 18


def _panel(rgb: np.ndarray | None, size: tuple[int, int]) -> Image.Image:
    if rgb is None:  # the camera has not looked yet
        return Image.new("RGB", size, (40, 40, 40))
    return Image.fromarray(rgb).resize(size, Image.BILINEAR)


def write_film(path: Path, film: list, label: dict, fps: float) -> bool:
    """Write ``film`` [(t_s, side RGB, camera RGB or None)] as a GIF; False if it is empty."""
    if not film:
        return False
    h, w = film[0][1].shape[:2]
    font = ImageFont.load_default()  # once: Pillow decodes its built-in font on every load
    cameras: dict[int, Image.Image] = {}  # a look is shown until the next: resized once
    frames = []
    for t, side, camera in film:
        canvas = Image.new("RGB", (2 * w, h + CAPTION_PX), (255, 255, 255))
        canvas.paste(_panel(side, (w, h)), (0, CAPTION_PX))
        key = id(camera)
        if key not in cameras:
            cameras[key] = _panel(camera, (w, h))
        canvas.paste(cameras[key], (w, CAPTION_PX))
        ImageDraw.Draw(canvas).text(
            (4, 3), f"t = {t:4.1f} s   side view | torso camera (last look)   guide "
            f"{label['guide']}, trajectory {label['trajectory']}", fill=(0, 0, 0), font=font)
        frames.append(canvas.quantize(colors=96, method=Image.Quantize.FASTOCTREE))
    with atomic_path(path) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                       duration=int(1000 / max(fps, 1e-3)), loop=0)
    return True
