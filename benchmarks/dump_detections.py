"""Dump every detection of a ball-set part (or compare against such a dump), to check that a
change to the detector leaves its answers bit-identical.

    .venv/bin/python benchmarks/dump_detections.py OUT.json [--part held_out] [--compare OLD]

Each frame's detection is written with every float as Python's repr (exact): centre, radius,
correlation, which search and which placer, the inliers, the affine, the polygon, the region;
None for no detection. With --compare, prints how many frames differ and the first few, and
exits 1 on any difference. Also prints the median detect time of a ball frame.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import ball_scenes  # noqa: E402

from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.vision import features as vision  # noqa: E402

SEEDS = {"tune": 0, "held_out": 1}  # as bench_vision_balls.py


def record(det) -> dict | None:
    """The detection's answer, every float exact (JSON keeps a float's repr)."""
    if det is None:
        return None
    return {"centre_px": list(det.centre_px), "radius_px": det.radius_px, "ncc": det.ncc,
            "search": det.search, "centre_source": det.centre_source,
            "radius_source": det.radius_source, "n_inliers": int(det.n_inliers),
            "n_matches": int(det.n_matches), "view": int(det.view),
            "affine": [list(r) for r in det.affine], "region_px": list(det.region_px),
            "polygon_px": [list(p) for p in det.polygon_px]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--part", choices=("held_out", "tune"), default="held_out")
    ap.add_argument("--per-cell", type=int, default=50)
    ap.add_argument("--empty", type=int, default=15)
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--compare", type=Path, help="a dump to compare against")
    args = ap.parse_args()
    cfg = VisionConfig()
    flat = load_reference(cfg)
    ref = vision.prepare_reference(flat, cfg)
    seed = args.seed + SEEDS[args.part]
    scenes = ball_scenes.ball_set(args.part, args.per_cell, seed, flat) + \
        ball_scenes.empty_set(args.part, args.empty, seed)
    out, ms = {}, []
    for s in scenes:
        t = time.perf_counter()
        det = vision.detect(ref, s.bgr, cfg)
        if s.centre_px is not None:
            ms.append((time.perf_counter() - t) * 1000)
        out[s.name] = record(det)
    args.out.write_text(json.dumps(out, indent=0))
    print(f"{len(out)} frames, {sum(v is not None for v in out.values())} detections; detect "
          f"{statistics.median(ms):.1f} ms median a ball frame; written to {args.out}")
    if args.compare:
        old = json.loads(args.compare.read_text())
        diff = [k for k in old.keys() | out.keys() if old.get(k, "missing") != out.get(k)]
        print(f"compared with {args.compare}: {len(diff)} of {len(old)} frames differ")
        for k in sorted(diff)[:5]:
            print(f"  {k}: {old.get(k)} -> {out.get(k)}")
        sys.exit(1 if diff else 0)


if __name__ == "__main__":
    main()
