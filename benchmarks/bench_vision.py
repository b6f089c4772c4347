"""Print detection accuracy and median ms per 640x480 frame, per detector.

    .venv/bin/python benchmarks/bench_vision.py [--scenes 60] [--seed 1] [--repeat 3]

"detect" is vision.detect alone with the reference described once (as a robot would);
"render+detect" adds the PyBullet ER_TINY_RENDERER frame. Scenes: random in-view balls at
0.5-2.5 m with 0-180 deg in-plane rotations, plus 10 ball-free views (half with distractors),
plus the same balls in random 3-D orientations.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace

import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.experiments import detection_accuracy as vision_accuracy
from biped_cli.experiments.detection import load_reference
from biped_cli.sim import scene
from biped_cli.vision import features as vision

CPU_MS: list[float] = []  # CPU time of every timed detect (all threads): less bound to load


def _median_ms(ref, frame, cfg, repeat: int) -> tuple[float, object]:
    """Median wall time (ms) of detect on one frame, and its result."""
    times, out = [], None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = vision.detect(ref, frame, cfg)
        times.append((time.perf_counter() - t) * 1000.0)
        CPU_MS.append((time.process_time() - c) * 1000.0)
    return statistics.median(times), out


def _override(cfg: VisionConfig, items: list[str]) -> VisionConfig:
    """cfg with FIELD=VALUE overrides, each value parsed as the field's default's type."""
    changes = {}
    for item in items:
        name, _, text = item.partition("=")
        kind = type(getattr(cfg, name))
        changes[name] = (text.lower() in ("1", "true", "yes") if kind is bool else
                         tuple(float(x) for x in text.split(",") if x) if kind is tuple else
                         kind(text))
    return replace(cfg, **changes)


def _good(s: vision_accuracy.Score) -> bool:
    """Found, centre within 0.15 ball radii (px) and within 5 cm (world): the brief's bar."""
    return s.found and s.centre_error_radii < 0.15 and s.world_error_m < 0.05


def main() -> None:
    """Run the benchmark and print one table row per detector."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=60)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3, help="timed repeats per frame")
    ap.add_argument("--detector", action="append", help="only these detectors")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a VisionConfig field, e.g. --set match_mode=threshold")
    args = ap.parse_args()
    base = _override(VisionConfig(), args.set)
    cases = vision_accuracy.random_balls(base, args.scenes, args.seed)
    renderer = scene.SceneRenderer(base, scene.default_camera(base))
    t = time.perf_counter()
    shots = [renderer.render(xy, rot) for xy, rot in cases]
    render_ms = (time.perf_counter() - t) * 1000.0 / len(shots)
    empty = [renderer.render(None, **v) for v in vision_accuracy.no_ball_views(base)]
    # Beyond the brief: the ball in any orientation, i.e. showing a side other than the
    # reference's pentagon-centred one.
    rng = np.random.default_rng(args.seed)
    quats = rng.normal(size=(len(cases), 4))
    tumbled = [renderer.render(xy, 0.0, orientation_xyzw=(q / np.linalg.norm(q)).tolist())
               for (xy, _), q in zip(cases, quats, strict=True)]
    renderer.close()
    print(f"{len(shots)} ball scenes (seed {args.seed}), {len(empty)} ball-free; "
          f"render {render_ms:.1f} ms/frame; default detector: {base.detector}")
    print(f"{'detector':8} {'found':>7} {'ctr err R':>9} {'world cm':>8} {'plane cm':>8} "
          f"{'false+':>6} {'detect ms':>9} {'p90 ms':>7} {'no-ball ms':>10} {'render+det':>10}")
    for name in args.detector or vision.available_detectors():
        cfg = replace(base, detector=name)
        ref = vision.prepare_reference(load_reference(cfg), cfg)
        ms, scores = [], []
        CPU_MS.clear()
        for shot in shots:
            m, det = _median_ms(ref, shot.bgr, cfg, args.repeat)
            ms.append(m)
            scores.append(vision_accuracy.score(det, shot, cfg))
        cpu_ms = statistics.median(CPU_MS)
        empty_ms, false_pos = [], 0
        for shot in empty:
            m, det = _median_ms(ref, shot.bgr, cfg, args.repeat)
            empty_ms.append(m)
            false_pos += det is not None
        ok = [s for s in scores if _good(s)]
        found = [s for s in scores if s.found]
        med = lambda xs: statistics.median(xs) if xs else float("nan")  # noqa: E731
        print(f"{name:8} {len(ok):3}/{len(scores):<3} "
              f"{med([s.centre_error_radii for s in found]):9.3f} "
              f"{100 * med([s.world_error_m for s in found]):8.2f} "
              f"{100 * med([s.plane_error_m for s in found if s.plane_error_m is not None]):8.2f} "
              f"{false_pos:3}/{len(empty):<2} {med(ms):9.1f} {np.percentile(ms, 90):7.1f} "
              f"{med(empty_ms):10.1f} {render_ms + med(ms):10.1f}")
        tumbled_ok = sum(_good(vision_accuracy.score(vision.detect(ref, t.bgr, cfg), t, cfg))
                         for t in tumbled)
        print(f"         any ball orientation: {tumbled_ok}/{len(tumbled)} found within "
              "0.15 radii and 5 cm")
        print(f"         CPU time per ball frame, median: {cpu_ms:.1f} ms (all threads; load "
              f"average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
        by_band = {}
        for s in scores:
            by_band.setdefault(min(int(s.distance_m * 2) / 2, 2.0), []).append(s)
        print("         found by distance: " + ", ".join(
            f"{b:.1f}-{b + 0.5:.1f} m {sum(x in ok for x in v)}/{len(v)}"
            for b, v in sorted(by_band.items())))


if __name__ == "__main__":
    main()
