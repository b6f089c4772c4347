"""Walks re-localizing the ball with camera ranging and with the depth buffer, guided and
free: outcome, stop gap, falls and the looks' range errors side by side.

Run from the checkout root: PYTHONPATH=. python benchmarks/walk_ranging.py [--positions 6]

Each walk starts aimed at the true ball (as benchmarks/walk_positions.py does), so what
differs between the two rangings is the re-localization at every touchdown alone.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from biped_cli.config import resolve
from biped_cli.experiments.detection import load_reference
from biped_cli.experiments.walk import reference
from biped_cli.locomotion import eyes
from biped_cli.locomotion.walking import walk

START_TOE_M = 0.15  # ankles at x = 0, the sole reaches 0.15 m ahead


def main() -> None:
    """Walk every position with each guide and ranging; print one table row per walk."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--positions", type=int, default=6)
    args = ap.parse_args()
    base = resolve(None, {"run": {"scenario": "bench"}})
    store = Path(tempfile.mkdtemp()) / "lookup.sqlite"
    r = base.vision.ball_radius_m
    ball_img = load_reference(base.vision)
    looks: list = []
    original = eyes.Eyes.look

    def recording(self, *a, **k):
        out = original(self, *a, **k)
        looks.append(out)
        return out

    eyes.Eyes.look = recording
    print("| guide | ranging | D (m) | outcome | gap (m) | falls | looks found | range error "
          "median / max (mm) |")
    print("|---|---|---|---|---|---|---|---|")
    for guide in ("sagittal", "none"):
        for ranging in ("camera", "depth"):
            cfg = dataclasses.replace(
                base, walk=dataclasses.replace(base.walk, guide=guide),
                vision=dataclasses.replace(base.vision, ranging=ranging))
            ref, slip, _ = reference(cfg, store)
            for d in np.linspace(0.8, 3.0, args.positions):
                looks.clear()
                x = START_TOE_M + d + r
                res = walk(cfg, ref, (x, 0.0), x, slip, reference_bgr=ball_img)
                err = [abs(k.range_error_m) * 1000 for k in looks if k.range_error_m is not None]
                e = f"{np.median(err):.1f} / {max(err):.1f}" if err else "-"
                print(f"| {guide} | {ranging} | {d:.2f} | {res.outcome} | {res.stop_gap_m:.3f} "
                      f"| {res.falls} | {sum(k.found for k in looks)}/{len(looks)} | {e} |",
                      flush=True)
    eyes.Eyes.look = original


if __name__ == "__main__":
    main()
