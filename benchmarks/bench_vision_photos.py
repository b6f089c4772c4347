"""Print detection on real photographs, both parts of the set, and the time per frame.

    .venv/bin/python benchmarks/bench_vision_photos.py [--balls 60] [--empty 30] [--repeat 3]
                                                        [--set FIELD=VALUE ...]

The set is tests/photo_scenes.py: the shipped ball composited into random 640x480 crops of
real photographs (radius 25-90 px, any rotation, a quarter cut by the frame edge, lighting
gradient, colour cast, noise, blur, JPEG), plus ball-free crops. "tune" photos were looked at
while choosing settings, "held out" ones were not. Found = a detection within 0.15 true radii
of the true centre; a detection farther off counts as "wrong place". Then the time of one
photo at 1100x900 and 6000x4000 (a composited frame scaled up), end to end through detect.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import photo_scenes  # noqa: E402
from bench_vision import _override  # noqa: E402

from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.vision import features as vision  # noqa: E402

PARTS = (("tune", photo_scenes.TUNE, 11), ("held out", photo_scenes.HELD_OUT, 12))


CPU_MS: list[float] = []  # process CPU time per detect call (both threads), less load-bound


def _timed(ref, frame, cfg, repeat: int):
    """Median wall time (ms) of detect on one frame, and its result."""
    times, out = [], None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = vision.detect(ref, frame, cfg)
        times.append((time.perf_counter() - t) * 1000.0)
        CPU_MS.append((time.process_time() - c) * 1000.0)
    return statistics.median(times), out


def _part(name, photos, seed, ref, ball, cfg, args) -> None:
    """One table row for one part of the set."""
    balls, empty = photo_scenes.photo_set(photos, ball, args.balls, args.empty, seed)
    errs, ms = [], []
    for s in balls:
        m, det = _timed(ref, s.bgr, cfg, args.repeat)
        ms.append(m)
        errs.append(photo_scenes.centre_error_radii(det, s))
    empty_ms, false = [], 0
    for s in empty:
        m, det = _timed(ref, s.bgr, cfg, args.repeat)
        empty_ms.append(m)
        false += det is not None
    good = [e for e in errs if e is not None and e < 0.15]
    wrong = sum(e is not None and e >= 0.15 for e in errs)
    found = [e for e in errs if e is not None]
    print(f"{name:9} {len(good):3}/{len(balls):<3} {statistics.median(found):8.3f} "
          f"{wrong:5} {false:3}/{len(empty):<3} {statistics.median(ms):8.1f} "
          f"{np.percentile(ms, 90):7.1f} {min(ms):5.1f}-{max(ms):<6.1f} "
          f"{statistics.median(empty_ms):8.1f} {np.percentile(empty_ms, 90):7.1f}")
    missed = [f"{s.name} (r {s.radius_px:.0f}, {'none' if e is None else f'{e:.2f} R'})"
              for s, e in zip(balls, errs, strict=True) if e is None or e >= 0.15]
    if missed:
        more = f" and {len(missed) - 8} more" if len(missed) > 8 else ""
        print(f"          missed: {', '.join(missed[:8])}{more}")


def _large(ref, ball, cfg, repeat: int) -> None:
    """Time of photos far larger than the work size, end to end through detect."""
    scene = photo_scenes.make_scene("coffee", ball, np.random.default_rng(7))
    for size in ((1100, 900), (6000, 4000)):
        big = cv2.resize(scene.bgr, size, interpolation=cv2.INTER_CUBIC)
        times, det = [], None
        for _ in range(repeat):
            t = time.perf_counter()
            det = vision.detect(ref, big, cfg)
            times.append((time.perf_counter() - t) * 1000.0)
        fx, fy = size[0] / 640, size[1] / 480  # the aspect changes too
        err = None if det is None else np.hypot(det.centre_px[0] / fx - scene.centre_px[0],
                                                 det.centre_px[1] / fy - scene.centre_px[1])
        print(f"{size[0]}x{size[1]} photo: {statistics.median(times):.0f} ms median "
              f"({min(times):.0f}-{max(times):.0f}, {repeat} runs); found "
              f"{det is not None}" + ("" if err is None else
                                      f", centre error {err / scene.radius_px:.3f} R"))


def main() -> None:
    """Run the photo benchmark: one row per part of the set, then the large photos."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--balls", type=int, default=60, help="ball photos per part")
    ap.add_argument("--empty", type=int, default=30, help="ball-free photos per part")
    ap.add_argument("--repeat", type=int, default=3, help="timed repeats per frame")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    args = ap.parse_args()
    cfg = _override(VisionConfig(), args.set)
    ball = load_reference(cfg)
    ref = vision.prepare_reference(ball, cfg)
    print(f"detector {cfg.detector}; {args.balls} ball + {args.empty} ball-free photos per "
          f"part; settings changed: {args.set or 'none'}")
    print(f"{'part':9} {'found':>7} {'err R':>8} {'wrong':>5} {'false':>6} {'ball ms':>8} "
          f"{'p90':>7} {'range':>12} {'empty ms':>8} {'p90':>7}")
    for name, photos, seed in PARTS:
        _part(name, photos, seed, ref, ball, cfg, args)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"CPU time per photo (all parts, both threads): median "
          f"{statistics.median(CPU_MS):.1f} ms; load average {load:.1f} on {os.cpu_count()} "
          "cores")
    _large(ref, ball, cfg, max(args.repeat, 5))


if __name__ == "__main__":
    main()
