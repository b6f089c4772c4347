"""The thesis's detection figures (Figs 9.8-9.11) as PNG files, drawn from a Detection.

Drawing is kept apart from detection: every function here takes images and numbers that
``biped_cli.vision.features`` already produced, and writes one PNG atomically, at once or
through a writer given as ``png`` (``biped_cli.outputs.pngs.PngWriter``, which encodes the
figures on worker threads while the next is drawn).
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from biped_cli.atomic import atomic_path
from biped_cli.errors import OutputError

GREEN, RED, YELLOW, CYAN = (0, 200, 0), (0, 0, 230), (0, 220, 255), (255, 200, 0)
# The "up" row filter alone: the same pixels, 15-20 % less encoding time than OpenCV's
# default choice among all filters, and a file no larger (OpenCV >= 4.10; else the default).
PNG_PARAMS = [cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_UP] \
    if hasattr(cv2, "IMWRITE_PNG_FILTER_UP") else []


def _bgr(image: np.ndarray) -> np.ndarray:
    image = image[..., :3] if image.ndim == 3 else cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    return np.ascontiguousarray(image)


def _gray3(image: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(cv2.cvtColor(_bgr(image), cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR)


def _titled(image: np.ndarray, title: str) -> np.ndarray:
    """The image with a white title band above it."""
    band = np.full((26, image.shape[1], 3), 255, np.uint8)
    cv2.putText(band, title, (4, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    return np.vstack([band, image])


def _row(images: list[np.ndarray], gap: int = 6) -> np.ndarray:
    """Images side by side, top-aligned, on white."""
    h = max(i.shape[0] for i in images)
    w = sum(i.shape[1] for i in images) + gap * (len(images) - 1)
    out = np.full((h, w, 3), 255, np.uint8)
    x = 0
    for i in images:
        out[:i.shape[0], x:x + i.shape[1]] = i
        x += i.shape[1] + gap
    return out


def encode_png(path: Path, image: np.ndarray) -> np.ndarray:
    """The PNG bytes of ``image`` (OutputError naming ``path`` if OpenCV cannot encode it)."""
    ok, buf = cv2.imencode(".png", image, PNG_PARAMS)
    if not ok:
        raise OutputError(f"cannot encode {path.name} as PNG")
    return buf


def save_png(path: Path, buf: np.ndarray) -> Path:
    """Write encoded PNG bytes to ``path`` atomically."""
    try:
        with atomic_path(path) as tmp:
            tmp.write_bytes(buf.tobytes())
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


def _write(path: Path, image: np.ndarray, png=None) -> Path:
    """Write the figure now, or hand it to ``png`` (an ``outputs.pngs.PngWriter``)."""
    path = Path(path)
    return save_png(path, encode_png(path, image)) if png is None else png.add(path, image)


def _points(image: np.ndarray, keypoints: np.ndarray) -> np.ndarray:
    """Gray image with every keypoint ([x, y, size, ...]) as a circle."""
    out = _gray3(image)
    for x, y, size in keypoints[:, :3]:
        r = max(2, int(round(size / 2)))
        cv2.circle(out, (int(round(x)), int(round(y))), r, GREEN, 1, cv2.LINE_AA)
        cv2.drawMarker(out, (int(round(x)), int(round(y))), RED, cv2.MARKER_CROSS, 4, 1)
    return out


def points_title(n: int, what: str) -> str:
    """The title of a points figure, e.g. '472 reference points (3 scales)': the count the
    console and detection.json give too."""
    return f"{n} {what}"


def draw_strongest_points(image: np.ndarray, keypoints: np.ndarray, path: Path, what: str,
                          points_what: str, png=None) -> Path:
    """Figs 9.8 / 9.9: the colour image, its gray version and every keypoint given."""
    panels = [_titled(_bgr(image), f"{what} (colour)"), _titled(_gray3(image), f"{what} (gray)"),
              _titled(_points(image, keypoints), points_title(len(keypoints), points_what))]
    return _write(path, _row(panels), png)


def _montage(reference: np.ndarray, scene: np.ndarray, ref_pts: np.ndarray,
             scene_pts: np.ndarray, inlier: np.ndarray, show_outliers: bool) -> np.ndarray:
    ref, sc = _gray3(reference), _gray3(scene)
    out = _row([ref, sc], gap=0)
    dx = ref.shape[1]
    for (x0, y0), (x1, y1), good in zip(ref_pts, scene_pts, inlier, strict=True):
        if not good and not show_outliers:
            continue
        colour = GREEN if good else RED
        p0, p1 = (int(round(x0)), int(round(y0))), (int(round(x1)) + dx, int(round(y1)))
        cv2.line(out, p0, p1, colour, 1, cv2.LINE_AA)
        cv2.circle(out, p0, 2, colour, -1)
        cv2.circle(out, p1, 2, colour, -1)
    return out


def draw_matches(reference: np.ndarray, scene: np.ndarray, detection, path: Path,
                 png=None) -> Path:
    """Fig 9.10: putative matches with outliers (red) above, inliers only below."""
    m = detection.matches
    rp = detection.reference_keypoints[m[:, 0], :2]
    sp = detection.scene_keypoints[m[:, 1], :2]
    top = _titled(_montage(reference, scene, rp, sp, detection.inliers, True),
                  f"putative matches incl. outliers ({len(m)}, {detection.detector})")
    bottom = _titled(_montage(reference, scene, rp, sp, detection.inliers, False),
                     f"inliers only ({detection.n_inliers})")
    return _write(path, np.vstack([top, bottom]), png)


def _outline(image: np.ndarray, detection) -> np.ndarray:
    out = image.copy()
    poly = np.round(np.asarray(detection.polygon_px)).astype(np.int32)
    cv2.polylines(out, [poly], True, YELLOW, 2, cv2.LINE_AA)
    cx, cy = (int(round(v)) for v in detection.centre_px)
    cv2.drawMarker(out, (cx, cy), CYAN, cv2.MARKER_CROSS, 12, 2)
    bx, by = (int(round(v)) for v in detection.bottom_left_px)
    cv2.circle(out, (bx, by), 4, RED, -1)
    return out


def draw_detected(scene: np.ndarray, detection, path: Path, png=None) -> Path:
    """Fig 9.11: the reference outline mapped into the scene, on gray and colour images."""
    panels = [_titled(_outline(_gray3(scene), detection), "detected ball (gray)"),
              _titled(_outline(_bgr(scene), detection), "detected ball (colour)")]
    return _write(path, _row(panels), png)


def draw_all(reference: np.ndarray, scene: np.ndarray, detection,
             reference_keypoints: np.ndarray, scene_keypoints: np.ndarray, out_dir: Path,
             reference_what: str = "reference points", scene_what: str = "scene points",
             matched_view: np.ndarray | None = None,
             png=None) -> dict[str, Path]:
    """Write every figure into out_dir; the match figures only when there is a detection.

    The point figures show exactly the points given, titled with their count. Fig 9.10
    draws the matches from matched_view, the synthesised view of the reference that
    verified, when it was not the reference itself. With ``png`` the files are written
    when that writer's block ends.
    """
    out_dir = Path(out_dir)
    files = {
        "reference_points": draw_strongest_points(
            reference, reference_keypoints, out_dir / "fig9_8_reference_points.png",
            "reference", reference_what, png),
        "scene_points": draw_strongest_points(
            scene, scene_keypoints, out_dir / "fig9_9_scene_points.png", "scene", scene_what,
            png),
    }
    if detection is not None:
        files["matches"] = draw_matches(reference if matched_view is None else matched_view,
                                        scene, detection,
                                        out_dir / "fig9_10_matches.png", png)
        files["detected"] = draw_detected(scene, detection, out_dir / "fig9_11_detected.png",
                                          png)
    return files
