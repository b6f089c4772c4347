"""Print the wall time of `biped detect --scene` on a 6000x4000 photo, as a whole process.

    .venv/bin/python benchmarks/bench_detect_photo.py [--runs 7] [--photo BIG.jpg]
                                                       [--size 6000x4000] [--grain 0] [--keep]

The photo is made here (not kept in git): the coffee scene of bench_vision_photos.py (the
shipped ball composited into a crop of tests/data/photos/coffee.jpg, seed 7) scaled up with
cv2.resize (cubic) to --size and saved as JPEG quality 90. An upscaled photo is smooth, so its
JPEG is small (1.3 MB) and quick to decode; --grain SIGMA adds Gaussian noise (grey levels,
seeded) for the detail of a camera's own 24 Mpx photo (σ 6: about 5 MB). Each run is a fresh
process, in turn with two references (a busy machine slows all alike): a bare `python -c
"import cv2; cv2.imread(BIG)"` (decoding the whole photo, the least any reader does) and
`python -c pass`.
Printed: the median and range of each, the load average, and what the last detect run found
against the truth (the centre in full-photo pixels, the radius).

The package's bytecode is compiled first (`compileall`), as `pip install` does: an
uncompiled editable checkout under PYTHONDONTWRITEBYTECODE compiles it anew every run.
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import photo_scenes  # noqa: E402

import biped_cli  # noqa: E402
from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402

BIPED = str(Path(sys.executable).with_name("biped"))
JPEG_QUALITY = 90


def make_photo(path: Path, size: tuple[int, int],
               grain: float = 0.0) -> tuple[tuple[float, float], float]:
    """Write the big test photo; the ball's true centre (full-photo px) and radius."""
    rng = np.random.default_rng(7)
    scene = photo_scenes.make_scene("coffee", load_reference(VisionConfig()), rng)
    big = cv2.resize(scene.bgr, size, interpolation=cv2.INTER_CUBIC)
    if grain > 0:
        noise = rng.normal(0.0, grain, big.shape).astype(np.float32)
        big = np.clip(big + noise, 0, 255).astype(np.uint8)
    if not cv2.imwrite(str(path), big, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY]):
        raise SystemExit(f"cannot write {path}")
    fx, fy = size[0] / scene.bgr.shape[1], size[1] / scene.bgr.shape[0]
    # 640x480 to 6000x4000 stretches x more than y: the ball's radius as their geometric mean
    return (scene.centre_px[0] * fx, scene.centre_px[1] * fy), scene.radius_px * np.sqrt(fx * fy)


def _time(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU (user + sys) seconds of one run of cmd."""
    r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall, r1 = time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main() -> None:
    """Make the photo, time the cases in turn, print the medians."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--photo", type=Path, help="where to write the photo [a temporary file]")
    ap.add_argument("--size", default="6000x4000", help="WxH of the photo")
    ap.add_argument("--grain", type=float, default=0.0, help="noise sigma, grey levels")
    ap.add_argument("--keep", action="store_true", help="keep the photo and the results")
    args = ap.parse_args()
    size = tuple(int(v) for v in args.size.lower().split("x"))
    compileall.compile_dir(str(Path(biped_cli.__file__).parent), quiet=1)
    work = Path(tempfile.mkdtemp(prefix="bench-detect-photo-"))
    photo = args.photo or work / f"big-{size[0]}x{size[1]}.jpg"
    truth, radius = make_photo(photo, size, args.grain)
    results = work / "results"
    cases = {
        "biped detect --scene BIG (whole process)": [BIPED, "detect", "--scene", str(photo),
                                                     "--results", str(results)],
        "python -c 'import cv2; cv2.imread(BIG)'": [sys.executable, "-c",
                                                    f"import cv2; cv2.imread({str(photo)!r})"],
        "python -c pass": [sys.executable, "-c", "pass"],
    }
    times: dict[str, list[float]] = {name: [] for name in cases}
    cpu: dict[str, list[float]] = {name: [] for name in cases}
    loads = [os.getloadavg()[0]]
    for _ in range(args.runs):
        for name, cmd in cases.items():
            wall, used = _time(cmd)
            times[name].append(wall)
            cpu[name].append(used)
        loads.append(os.getloadavg()[0])
    print(f"{photo.name}: {size[0]}x{size[1]} JPEG q{JPEG_QUALITY}, grain {args.grain:g}, "
          f"{photo.stat().st_size / 1e6:.1f} MB; {args.runs} runs each, in turn; load average "
          f"{min(loads):.2f}-{max(loads):.2f} on {os.cpu_count()} cores")
    for name, t in times.items():
        print(f"{name:44s} median {statistics.median(t):5.2f} s  ({min(t):.2f}-{max(t):.2f}); "
              f"CPU {statistics.median(cpu[name]):.2f} s")
    ref = statistics.median(times["python -c 'import cv2; cv2.imread(BIG)'"])
    print(f"detect / bare decode: {statistics.median(times[next(iter(cases))]) / ref:.2f}x")
    found = sorted(results.glob("detect-*/detection.json"))
    det = json.loads(found[-1].read_text())["detection"] if found else None
    if det is None:
        print("the ball was NOT found")
    else:
        err = np.hypot(det["centre_px"][0] - truth[0], det["centre_px"][1] - truth[1])
        print(f"found at ({det['centre_px'][0]:.1f}, {det['centre_px'][1]:.1f}), radius "
              f"{det['radius_px']:.1f} px; truth ({truth[0]:.1f}, {truth[1]:.1f}), radius "
              f"{radius:.1f}: centre error {err:.1f} px = {err / radius:.3f} R")
    if args.keep:
        print(f"kept {work}")
    else:
        subprocess.run(["rm", "-rf", str(work)], check=False)


if __name__ == "__main__":
    main()
