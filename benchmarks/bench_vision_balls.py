"""Print detection on the broader ball set: found per size band and background kind.

    .venv/bin/python benchmarks/bench_vision_balls.py [--part held_out|tune|both]
        [--per-cell 50] [--empty 15] [--seed 19] [--set FIELD=VALUE ...] [--show-misses]
        [--compare "FIELD=VALUE;FIELD=VALUE" ...]

The set is tests/ball_scenes.py: balls of radius 15-150 px (four bands), flat and 3-D shaded,
30 % partly occluded (up to 30 % of the ball hidden), half motion-blurred, JPEG'd, on grass,
gravel, carpet and cluttered photos; ball-free frames of each kind, half with a look-alike.
Found = a detection within 0.15 true radii of the true centre; farther off = "wrong place".
--show-misses lists each ball missed with its cause, by the stage that lost it (never found;
the fitted transform's centre right but placed off; the fit 0.15-0.5 R off and not brought
within 0.15 R by the placing; the fit farther off), and counts the causes per kind.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import ball_scenes  # noqa: E402
from bench_vision import _override  # noqa: E402

from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.vision import features as vision  # noqa: E402

SEEDS = {"tune": 0, "held_out": 1}  # added to --seed: the two parts never share a draw


def _err(det, s) -> float | None:
    if det is None:
        return None
    return float(((det.centre_px[0] - s.centre_px[0]) ** 2 + (det.centre_px[1] - s.centre_px[1])
                  ** 2) ** 0.5 / s.radius_px)


def _table(rows, key_name: str, keys, key_of) -> None:
    print(f"  {key_name:10} {'found':>9} {'%':>6} {'wrong':>5} {'median err R':>12}")
    for k in keys:
        got = [(s, e) for s, e in rows if key_of(s) == k]
        ok = sum(e is not None and e < 0.15 for _, e in got)
        wrong = sum(e is not None and e >= 0.15 for _, e in got)
        errs = [e for _, e in got if e is not None]
        med = statistics.median(errs) if errs else float("nan")
        print(f"  {str(k):10} {ok:4}/{len(got):<4} {100 * ok / max(len(got), 1):6.1f} "
              f"{wrong:5} {med:12.3f}")


def _part(part, args, cfg, ref, flat) -> None:
    t0 = time.perf_counter()
    balls = ball_scenes.ball_set(part, args.per_cell, args.seed + SEEDS[part], flat)
    empty = ball_scenes.empty_set(part, args.empty, args.seed + SEEDS[part])
    gen = time.perf_counter() - t0
    _run(part, args, cfg, ref, balls, empty, gen)
    for variant in args.compare:  # the ablation: each variant on the same frames
        vcfg = _override(cfg, variant.split(";"))
        print(f"\n--- {part}, {variant}:")
        _run(part, args, vcfg, vision.prepare_reference(flat, vcfg), balls, empty, gen)


def _run(part, args, cfg, ref, balls, empty, gen) -> None:
    rows, ms, fits = [], [], []
    for s in balls:
        t = time.perf_counter()
        det = vision.detect(ref, s.bgr, cfg)
        ms.append((time.perf_counter() - t) * 1000)
        rows.append((s, _err(det, s)))
        fits.append(_fit_err(ref, det, s))
    false, free_ms = [], []
    for s in empty:
        t = time.perf_counter()
        if vision.detect(ref, s.bgr, cfg) is not None:
            false.append(s)
        free_ms.append((time.perf_counter() - t) * 1000)
    ok = sum(e is not None and e < 0.15 for _, e in rows)
    never = sum(e is None for _, e in rows)
    print(f"\n{part}: {ok}/{len(rows)} found ({100 * ok / len(rows):.1f} %), {never} never "
          f"found, {len(false)}/{len(empty)} false balls on ball-free frames; detect "
          f"{statistics.median(ms):.1f} ms median a ball frame, "
          f"{statistics.median(free_ms) if free_ms else float('nan'):.1f} ms a ball-free one; "
          f"set generated in {gen:.0f} s")
    bands = [f"{lo:.0f}-{hi:.0f}" for lo, hi in ball_scenes.BANDS_PX]
    _table(rows, "radius px", bands, lambda s: bands[ball_scenes.band_of(s.radius_px)])
    _table(rows, "kind", ball_scenes.KINDS, lambda s: s.kind)
    _table(rows, "ball", ("flat", "3d"), lambda s: s.style)
    _table(rows, "occluded", (False, True), lambda s: s.occluded > 0)
    _table(rows, "blurred", (False, True), lambda s: s.blur_px > 0)
    print("  found per kind x radius band: " + "  ".join(f"{b:>9}" for b in bands))
    for k in ball_scenes.KINDS:
        cells = []
        for b in bands:
            got = [e for s, e in rows if s.kind == k and bands[ball_scenes.band_of(s.radius_px)]
                   == b]
            cells.append(f"{sum(e is not None and e < 0.15 for e in got):4}/{len(got):<4}")
        print(f"  {k:29}" + "  ".join(f"{c:>9}" for c in cells))
    print("  cells (kind x band) below 98 %: " + (", ".join(
        f"{k} {b} {sum(e is not None and e < 0.15 for s, e in rows if s.kind == k and bands[ball_scenes.band_of(s.radius_px)] == b)}/"  # noqa: E501
        f"{sum(1 for s, _ in rows if s.kind == k and bands[ball_scenes.band_of(s.radius_px)] == b)}"  # noqa: E501
        for k in ball_scenes.KINDS for b in bands
        if sum(e is not None and e < 0.15 for s, e in rows if s.kind == k and bands[
            ball_scenes.band_of(s.radius_px)] == b) < 0.98 * sum(
            1 for s, _ in rows if s.kind == k and bands[ball_scenes.band_of(s.radius_px)] == b))
        or "none"))
    if false:
        print("  false balls: " + ", ".join(s.name for s in false))
    if args.show_misses:
        _misses(rows, fits)


def _fit_err(ref, det, s) -> float | None:
    """How far (true radii) the fitted transform put the ball's centre, before the outline
    and the placer moved it; None without a detection."""
    if det is None:
        return None
    c = np.asarray(det.affine) @ np.r_[ref.centre, 1.0]
    return float(np.hypot(c[0] - s.centre_px[0], c[1] - s.centre_px[1]) / s.radius_px)


def _cause(e, fit) -> str:
    """Why a ball was missed, by the stage that lost it."""
    if e is None:
        return "never found"
    if fit < 0.15:
        return "fit right, placed off"
    return "fit 0.15-0.5 R off, not recovered" if fit < 0.5 else "fit > 0.5 R off"


def _misses(rows, fits) -> None:
    """Each ball missed, with its cause (never found; the fitted transform's centre within
    0.15 R but placed farther; the fit 0.15-0.5 R off, a 3-D ball's usual, and the placing not
    bringing it within 0.15 R; the fit farther, a chance pattern or another place), then the
    causes per kind."""
    tally: dict = {}
    for (s, e), fit in zip(rows, fits):
        if e is None or e >= 0.15:
            cause = _cause(e, fit)
            tally[s.kind, cause] = tally.get((s.kind, cause), 0) + 1
            print(f"  missed {s.name}: occluded {s.occluded:.2f}, blur {s.blur_px:.1f}, "
                  f"{'none' if e is None else f'{e:.2f} R (fit {fit:.3f} R)'}: {cause}")
    causes = ("never found", "fit right, placed off", "fit 0.15-0.5 R off, not recovered",
              "fit > 0.5 R off")
    print("  misses by cause:       " + "  ".join(
        f"{c:>12}" for c in ("never found", "placed off", "fit < 0.5 R", "fit > 0.5 R")))
    for k in ball_scenes.KINDS:
        print(f"  {k:22} " + "  ".join(f"{tally.get((k, c), 0):12}" for c in causes))


def main() -> None:
    """Run the set's parts and print their tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("held_out", "tune", "both"), default="held_out")
    ap.add_argument("--per-cell", type=int, default=50, help="balls per kind and size band")
    ap.add_argument("--empty", type=int, default=15, help="ball-free frames per kind")
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    ap.add_argument("--show-misses", action="store_true")
    ap.add_argument("--compare", action="append", default=[], metavar="F=V[;F=V]",
                    help="also run these settings on the same frames (the ablation)")
    args = ap.parse_args()
    cfg = _override(VisionConfig(), args.set)
    flat = load_reference(cfg)
    ref = vision.prepare_reference(flat, cfg)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"detector {cfg.detector}; settings changed: {args.set or 'none'}; load average "
          f"{load:.1f} on {os.cpu_count()} cores")
    for part in (("tune", "held_out") if args.part == "both" else (args.part,)):
        _part(part, args, cfg, ref, flat)


if __name__ == "__main__":
    main()
