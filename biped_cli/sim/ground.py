"""The ground plane painted from its texture in closed form, for PyBullet's TinyRenderer.

TinyRenderer shades a flat, textured square pixel by pixel (about half a microsecond each, most
of a camera frame's cost), yet every pixel of a plane follows in closed form: the plane maps to
the image by a homography, its normal is constant, so a directional light shades all of it by
one factor, and the renderer samples its texture at the nearest texel. ``paint`` computes those
pixels, their depth-buffer values and where the plane is seen; the renderer then draws only the
other bodies over it (everything stands on the ground, so the plane never hides anything).
The same pixels as TinyRenderer's but for ~0.1 % a texel boundary taken the other way and,
where texel x light is a whole number, sometimes a level less (float rounding in the
renderer's per-pixel normal); the same depths and segmentation. ``tests/test_ground.py``
compares the two.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ground:
    """A square at z = 0, ``half_size_m`` each way, its texture repeated every ``tile_m``."""

    texture_rgb: np.ndarray  # (H, W, 3) uint8 RGB, row 0 at texture coordinate v = 0
    half_size_m: float
    tile_m: float


def load_ground(texture_path, half_size_m: float, tile_m: float) -> Ground:
    """The ground of an OBJ square like ``scene_assets.ground_obj``'s, textured from a file."""
    import cv2  # only where a textured ground is drawn

    bgr = cv2.imread(str(texture_path), cv2.IMREAD_COLOR)
    # the renderer's texture rows run from v = 0 upwards: the image's last row first
    return Ground(np.ascontiguousarray(bgr[::-1, :, ::-1]), half_size_m, tile_m)


# PyBullet's TinyRenderer without a light given: this direction (z up), these coefficients
DEFAULT_LIGHT = ((-50.0, 30.0, 100.0), 0.6, 0.35, 0.05)
SHININESS = 2.0  # the renderer's specular exponent for a model without a specular map


def scene_ground() -> Ground:
    """The camera scene's ground (``sim.scene``): ``scene_assets``' square and grass."""
    from biped_cli.sim import scene_assets

    texture = scene_assets.ensure_assets()[scene_assets.GROUND_TEXTURE]
    return load_ground(texture, scene_assets.GROUND_HALF_M, scene_assets.GROUND_TILE_M)


def intensity(light_dir, ambient: float, diffuse: float, specular: float) -> np.float32:
    """TinyRenderer's shading factor for an upward normal under the directional light
    ``light_dir`` (towards the light): ambient + diffuse * n.l + specular * (n.l)^2, in single
    precision as the renderer computes it, uncapped (the reflection of the light about the
    normal has z = n.l, so the specular term is constant on the plane too)."""
    lv = np.asarray(light_dir, np.float32)
    lz = np.float32(lv[2] / np.float32(np.sqrt(np.sum(lv * lv, dtype=np.float32))))
    lit = np.float32(max(lz, np.float32(0.0)))
    return (np.float32(ambient) + np.float32(diffuse) * lit
            + np.float32(specular) * np.float32(lit ** np.float32(SHININESS)))


def paint(ground: Ground, view: np.ndarray, proj: np.ndarray, width: int, height: int,
          factor: np.float32) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The plane as TinyRenderer draws it into a ``width`` x ``height`` frame with these
    (column-vector) matrices: RGB (H, W, 3) uint8, depth buffer (H, W) float32 in [0, 1],
    and where the plane is seen (H, W) bool (elsewhere the RGB and depth are meaningless)."""
    import cv2  # only where a textured ground is drawn

    m = np.asarray(proj, float) @ np.asarray(view, float)
    th, tw = ground.texture_rgb.shape[:2]
    s, tile = ground.half_size_m, ground.tile_m
    # pixel (i, j) is sampled at NDC (2i / W - 1, 1 - 2 (j + 1) / H), as the renderer does
    to_ndc = np.array([[2.0 / width, 0.0, -1.0], [0.0, -2.0 / height, 1.0 - 2.0 / height],
                       [0.0, 0.0, 1.0]])
    plane = m[:, [0, 1, 3]]  # (x, y, 1) on the plane -> clip coordinates
    to_world = np.linalg.inv(plane[[0, 1, 3]]) @ to_ndc  # pixel -> (x, y, 1), up to scale
    # the texture repeats every tile: count texels from the tile under the camera, so that
    # OpenCV's 16-bit map coordinates hold; its nearest neighbour rounds, the renderer floors
    eye = np.linalg.inv(np.asarray(view, float))[:2, 3]
    origin = -s + tile * np.floor((eye + s) / tile)
    to_texel = np.array([[tw / tile, 0.0, -origin[0] * tw / tile - 0.5],
                         [0.0, th / tile, -origin[1] * th / tile - 0.5], [0.0, 0.0, 1.0]])
    shade = np.floor(np.arange(256, dtype=np.float32) * factor).clip(0, 255).astype(np.uint8)
    rgb = cv2.warpPerspective(cv2.LUT(ground.texture_rgb, shade), to_texel @ to_world,
                              (width, height), flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
                              borderMode=cv2.BORDER_WRAP)
    # clip w, clip z, x and y are ratios of affine functions of the pixel
    i = np.arange(width, dtype=np.float32)
    j = np.arange(height, dtype=np.float32)[:, None]

    def affine(row):
        a, b, c = (np.float32(v) for v in row)
        return a * i + (b * j + c)

    scale = affine(to_world[2])
    clip = plane @ to_world  # pixel -> clip coordinates, up to the same scale
    w, z = affine(clip[3]), affine(clip[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc_z = z / w
        seen = ((w * scale > 0) & (np.abs(ndc_z) <= 1.0)
                & (np.abs(affine(to_world[0]) / scale) <= s)
                & (np.abs(affine(to_world[1]) / scale) <= s))
    return rgb, (np.float32(0.5) * ndc_z + np.float32(0.5)), seen


def underlay(ground: Ground, light, view, proj, rgb: np.ndarray, depth: np.ndarray,
             seg: np.ndarray, ground_id: int) -> None:
    """Put the painted plane under a frame drawn without it, in place: wherever nothing else
    was drawn (segmentation -1) and the plane is seen, its colour, depth and ``ground_id``;
    ``light`` = (direction towards it, ambient, diffuse, specular), as the frame was drawn."""
    h, w = seg.shape
    g_rgb, g_depth, seen = paint(ground, view, proj, w, h, intensity(*light))
    import cv2  # only where a textured ground is drawn

    fill = seen & (seg < 0)
    mask = fill.view(np.uint8)
    cv2.copyTo(g_rgb, mask, rgb)  # in place: OpenCV's masked copy is ~50x numpy's here
    cv2.copyTo(g_depth, mask, depth)
    np.putmask(seg, fill, np.int32(ground_id))
