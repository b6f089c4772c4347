"""``walk.gif``: the walk seen from beside it and through the torso camera, frame by frame.

The frames are rendered headless during the walk (``locomotion.walking.Watch``); this module
only lays them side by side under a caption strip (time, guide, trajectory, what each panel
is), holds the last frame with the outcome written on it (``ending``), and writes the
animated GIF with Pillow, atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from biped_cli.atomic import atomic_path

WALK_GIF = "walk.gif"
CAPTION_PX = 22
FONT_PX = 13
HOLD_S = 2.5  # the last frame, with the outcome, is held this long


def _panel(rgb: np.ndarray | None, size: tuple[int, int]) -> Image.Image:
    if rgb is None:  # no camera (walk.relocalize off)
        return Image.new("RGB", size, (40, 40, 40))
    return Image.fromarray(rgb).resize(size, Image.BILINEAR)


def _font(px: int):
    try:
        return ImageFont.load_default(size=px)
    except (TypeError, OSError):  # Pillow without FreeType: its fixed bitmap font
        return ImageFont.load_default()


def _banner(canvas: Image.Image, text: str, font) -> Image.Image:
    """The last frame with ``text`` on a white band across its foot."""
    out = canvas.copy()
    draw = ImageDraw.Draw(out)
    lines = text.split("\n")
    band = (FONT_PX + 6) * len(lines) + 8
    draw.rectangle((0, out.height - band, out.width, out.height), fill=(255, 255, 255))
    for k, line in enumerate(lines):
        draw.text((8, out.height - band + 4 + k * (FONT_PX + 6)), line, fill=(0, 0, 0),
                  font=font)
    return out


def write_film(path: Path, film: list, label: dict, fps: float, ending: str | None = None,
               panels: tuple[str, str] = ("following camera", "torso camera (live)")) -> bool:
    """Write ``film`` [(t_s, side RGB, camera RGB or None)] as a GIF, the last frame held
    ``HOLD_S`` with ``ending`` written on it; False if the film is empty."""
    if not film:
        return False
    h, w = film[0][1].shape[:2]
    font = _font(FONT_PX)  # once: Pillow decodes its built-in font on every load
    frames, canvas = [], None
    for t, side, camera in film:
        canvas = Image.new("RGB", (2 * w, h + CAPTION_PX), (255, 255, 255))
        canvas.paste(_panel(side, (w, h)), (0, CAPTION_PX))
        canvas.paste(_panel(camera, (w, h)), (w, CAPTION_PX))
        draw = ImageDraw.Draw(canvas)
        draw.text((4, 4), f"t = {t:4.1f} s  {panels[0]}", fill=(0, 0, 0), font=font)
        draw.text((w + 4, 4), f"{panels[1]}   guide {label['guide']}, {label['trajectory']}",
                  fill=(0, 0, 0), font=font)
        frames.append(canvas.quantize(colors=96, method=Image.Quantize.FASTOCTREE))
    durations = [int(1000 / max(fps, 1e-3))] * len(frames)
    if ending:
        frames.append(_banner(canvas, ending, font).quantize(
            colors=96, method=Image.Quantize.FASTOCTREE))
        durations.append(int(1000 * HOLD_S))
    with atomic_path(path) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                       duration=durations, loop=0)
    return True
