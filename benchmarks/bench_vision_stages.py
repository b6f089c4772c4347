"""Print, stage by stage, why balls of the broader set are not found (issue 19).

    PYTHONPATH=benchmarks .venv/bin/python benchmarks/bench_vision_stages.py [--part tune]
        [--per-cell 50] [--seed 19] [--kind gravel] [--style 3d] [--band 0] [--limit 20]
        [--set FIELD=VALUE ...]

For each ball the detector does not find (the same frames as bench_vision_balls.py), it
prints: the whole frame's points on the ball and their matches to the reference and to each
synthesised view; whether a vote candidate, contrast blob or contrast peak lies at the ball
(its rank); and the best fit at the ball's true place with every verification bar removed —
on the whole frame's matches there, and on the region described afresh at each width —
with its inliers and correlation per view of the reference. A ball whose fit at the true
place passes the bars was lost by the candidates; one whose fit does not was lost by
matching or by verification.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import ball_scenes  # noqa: E402
from bench_vision import _override  # noqa: E402
from bench_vision_balls import SEEDS  # noqa: E402

from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.vision import features as vision  # noqa: E402
from biped_cli.vision.candidates import contrast_blobs, contrast_peaks, vote_candidates  # noqa: E402,E501
from biped_cli.vision.detectors import features, make_detector  # noqa: E402
from biped_cli.vision.matching import _verify_view, match, search_region  # noqa: E402


def _near(c, r, centre, radius) -> bool:
    return np.hypot(*(np.asarray(centre) - c)) < 0.5 * r and 0.5 < radius / r < 2.0


def _rank(boxes, c, r) -> str:
    for i, (x, y, w, h) in enumerate(boxes):
        if _near(c, r, (x + w / 2, y + h / 2), max(w, h) / 2.6):
            return f"#{i + 1}/{len(boxes)}"
    return f"-/{len(boxes)}"


def _verdict(found) -> str:
    return (
        f"verifies ({found['n_inliers']} inliers @{found['ncc']:.2f}, view {found['view']})"
        if found is not None else "fails")


def _fits(ref, pts, pairs, gray, open_cfg, size_range) -> str:
    """Best fit per view with no bar: 'view:inliers/matches@ncc'."""
    out = []
    view_of = ref.view_of[pairs[:, 0]] if len(pairs) else np.zeros(0, int)
    for v in range(len(ref.views)):
        sel = pairs[view_of == v]
        got = _verify_view(ref, pts, sel, gray, open_cfg, size_range, v) if len(sel) >= 3 \
            else None
        out.append(f"v{v}:{got['n_inliers']}/{len(np.unique(sel[:, 1]))}@{got['ncc']:.2f}"
                   if got else f"v{v}:-/{len(sel)}")
    return " ".join(out)


def _stages(ref, s, cfg, open_cfg) -> None:
    gray, f = vision.work_image(s.bgr, cfg)
    c, r = np.array(s.centre_px) * f, s.radius_px * f
    pts, desc = features(make_detector(cfg.detector, cfg.frame_points), gray, cfg.frame_points)
    on = np.hypot(*(pts[:, :2] - c).T) < r
    pairs = match(ref, desc, cfg, "all")
    on_pairs = pairs[on[pairs[:, 1]]]
    votes = vote_candidates(ref, pts, pairs, gray.shape, cfg)
    vote_boxes = [v.box for v in votes]
    print(f"  {s.name} (blur {s.blur_px:.1f}, occluded {s.occluded:.2f}): r {r:.0f} work px, "
          f"{on.sum()} of {len(pts)} frame points on the ball, {len(on_pairs)} matches there; "
          f"vote {_rank(vote_boxes, c, r)}, blob {_rank(contrast_blobs(gray, cfg), c, r)}, "
          f"peak {_rank(contrast_peaks(gray, cfg), c, r)}")
    fits = _fits(ref, pts, on_pairs, gray, open_cfg, (1.2 * r, 3.4 * r))
    print(f"    frame points at the ball: {fits}")
    side = int(2.6 * r) + 4
    x0, y0 = int(max(0, c[0] - side / 2)), int(max(0, c[1] - side / 2))
    box = (x0, y0, min(side, gray.shape[1] - x0), min(side, gray.shape[0] - y0))
    det = make_detector(cfg.detector, cfg.n_scene_points)
    for target in (cfg.region_target_px, 80.0, 48.0):
        x, y, w, h = box
        scale = float(np.clip(target / max(w, h), 0.5, 6.0))
        crop = cv2.resize(gray[y:y + h, x:x + w], None, fx=scale, fy=scale,
                          interpolation=cv2.INTER_CUBIC if scale > 1 else cv2.INTER_AREA)
        rp, rd = features(det, crop, cfg.n_scene_points)
        if rd is None:
            print(f"    region at {target:.0f} px: no points")
            continue
        sd = max(crop.shape)
        print(f"    region at {target:.0f} px ({len(rp)} points): "
              f"{_fits(ref, rp, match(ref, rd, cfg, 'all'), crop, open_cfg, (0.3 * sd, 1.6 * sd))}")
    # The pipeline's own searches of the region at the true place, with the bars kept.
    large = max(box[2:]) > 2.6 * cfg.region_max_radius_px
    plain = search_region(ref, det, gray, box, cfg, strict=large)
    sharp = search_region(ref, det, gray, box, cfg, deblur=True) if cfg.deblur_lengths_px \
        else None
    print(f"    at the true place, bars kept: region {_verdict(plain)}, "
          f"deblurred {_verdict(sharp)}")


def main() -> None:
    """Run the detector on the part and print each miss's stages."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("held_out", "tune"), default="tune")
    ap.add_argument("--per-cell", type=int, default=50)
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--kind", default=None)
    ap.add_argument("--style", default=None)
    ap.add_argument("--band", type=int, default=None)
    ap.add_argument("--limit", type=int, default=20)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    args = ap.parse_args()
    cfg = _override(VisionConfig(), args.set)
    open_cfg = replace(cfg, min_inliers=3, min_inlier_ratio=0.0, min_ncc=-1.0)
    flat = load_reference(cfg)
    ref = vision.prepare_reference(flat, cfg)
    balls = ball_scenes.ball_set(args.part, args.per_cell, args.seed + SEEDS[args.part], flat)
    shown = 0
    for s in balls:
        if ((args.kind and s.kind != args.kind) or (args.style and s.style != args.style)
                or (args.band is not None and ball_scenes.band_of(s.radius_px) != args.band)):
            continue
        det = vision.detect(ref, s.bgr, cfg)
        if det is not None:
            continue  # found (placed right or wrong): not this benchmark's concern
        _stages(ref, s, cfg, open_cfg)
        shown += 1
        if shown >= args.limit:
            break
    print(f"{shown} never-found balls shown")


if __name__ == "__main__":
    main()
