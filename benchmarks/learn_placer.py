"""Train the learned placer (biped_cli/vision/placer.py) on tune-part draws of the ball set only.

    .venv/bin/python benchmarks/learn_placer.py [--model fit|first] [--seeds 19 119]
        [--per-cell 30] [--circles 40] [--hidden 24] [--epochs 60] [--out PATH]

For every tune-part ball that feature matching finds and whose centre would be refined (a fit
correlating under ``trusted_ncc``, or a synthesised view's), ``--circles`` circles are drawn
about the true one: a quarter on it, the rest up to 0.6 radii off. ``--model first`` (the
first placer, ``data/ball_placer.npz``): radius within ±15 %, a circle within 0.1 radii of
the true centre is ball, one farther than 0.2 radii not (those between are left out).
``--model fit`` (the default, ``data/ball_placer_fit.npz``): radius within ±20 %, ball only
within 0.1 radii *and* 5 % of the true radius, not ball farther than 0.2 radii or 10 % (a
circle shrunk onto the lit panels of a shaded ball is not the ball's), and the network also
reads each circle against the transform's fit (``placer.fit_features``). Features are taken
on the probability map learnt about the transform's fit, as at run time. The held-out part is
never drawn here.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import ball_scenes  # noqa: E402

from biped_cli.assets import asset_path  # noqa: E402
from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.vision import features as vision  # noqa: E402
from biped_cli.vision import placer  # noqa: E402


def _fit_of(det, ref) -> tuple[np.ndarray, float, np.ndarray]:
    """The transform's centre and radius (frame px) and the inlier points of a detection."""
    a = np.asarray(det.affine)
    centre = a[:, :2] @ ref.centre + a[:, 2]
    sv = np.linalg.svd(a[:, :2], compute_uv=False)
    inl = det.matches[det.inliers]
    return centre, float(np.sqrt(sv[0] * sv[1])) * ref.radius, det.scene_keypoints[inl[:, 1], :2]


def _circles(s, det, ref, rng, n: int, fit: bool):
    """Features and labels of n circles about the true outline of one ball, or None."""
    centre, radius, inside = _fit_of(det, ref)
    got = placer.circle_maps(s.bgr, 1.0, centre, radius, inside)
    if got is None:
        return None
    m, to_map, _, k = got
    off = rng.uniform(0.0, 0.6, n) * (np.arange(n) >= n // 4)
    ang = rng.uniform(0.0, 2 * np.pi, n)
    cs = to_map(s.centre_px) + k * s.radius_px * off[:, None] * np.c_[np.cos(ang), np.sin(ang)]
    dr = rng.uniform(-0.2, 0.2, n) if fit else rng.uniform(-0.15, 0.15, n)
    rs = k * s.radius_px * (1.0 + dr)
    if fit:  # a ball's circle has its radius too
        ball = (off < 0.1) & (np.abs(dr) < 0.05)
        keep = ball | (off > 0.2) | (np.abs(dr) > 0.1)
    else:
        ball = off < 0.1
        keep = ball | (off > 0.2)
    x = placer.features(m, cs[keep], rs[keep])
    if fit:
        x = np.c_[x, placer.fit_features(cs[keep], rs[keep], (to_map(centre), radius * k,
                                                              det.ncc, det.view))]
    return x, ball[keep].astype(float)


def main() -> None:
    """Draw the tune part, collect circles, train and write the weights."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[19, 119],
                    help="tune-part draws (the bench's tune part is --seed 19)")
    ap.add_argument("--per-cell", type=int, default=30)
    ap.add_argument("--circles", type=int, default=40, help="circles drawn per ball")
    ap.add_argument("--hidden", type=int, default=24)
    ap.add_argument("--epochs", type=int, default=60)
    ap.add_argument("--model", choices=tuple(placer.PLACER_FILES), default="fit")
    ap.add_argument("--out", type=Path, help="default: the model's shipped file")
    args = ap.parse_args()
    out = args.out or asset_path(placer.PLACER_FILES[args.model])
    cfg = VisionConfig(learned_placer=False)
    flat = load_reference(cfg)
    ref = vision.prepare_reference(flat, cfg)
    rng = np.random.default_rng(args.seeds[0])
    xs, ys, t0, used = [], [], time.perf_counter(), 0
    for seed in args.seeds:
        for s in ball_scenes.ball_set("tune", args.per_cell, seed, flat):
            det = vision.detect(ref, s.bgr, cfg)
            if det is None or (det.ncc >= cfg.trusted_ncc and det.view == 0):
                continue  # not found, or its fitted centre is kept: nothing to place
            got = _circles(s, det, ref, rng, args.circles, args.model == "fit")
            if got is not None:
                xs.append(got[0])
                ys.append(got[1])
                used += 1
    x, y = np.concatenate(xs), np.concatenate(ys)
    model = placer.train(x, y, args.hidden, args.epochs, seed=args.seeds[0])
    model.save(out)
    acc = float(((model.score(x) > 0) == (y > 0.5)).mean())
    print(f"{used} balls of tune draws {args.seeds}, {len(x)} circles ({100 * y.mean():.0f} % "
          f"ball); training accuracy {100 * acc:.1f} %; {time.perf_counter() - t0:.0f} s; "
          f"wrote {out}")


if __name__ == "__main__":
    main()
