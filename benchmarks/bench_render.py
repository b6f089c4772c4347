"""What a rendered frame costs with the ground painted in closed form (``sim.ground``,
``vision.paint_ground``) and drawn by TinyRenderer, and how far apart their pixels are.

    python benchmarks/bench_render.py [--repeats 15]

The camera scene at 640 x 480 and 320 x 240 (the ball 2 m ahead of the default camera) and the
film's side view (320 x 240, the film's camera) are rendered ``--repeats`` times each way, in
turn; the figures are median milliseconds, and the share of pixels that are identical and
within one level of each other.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import time

import numpy as np

from biped_cli.config import resolve
from biped_cli.locomotion.walking import FILM_VIEW, motors
from biped_cli.sim.scene import SceneRenderer
from biped_cli.sim.walkworld import WalkWorld


def _timed(draw, repeats: int) -> tuple[float, np.ndarray]:
    image = draw()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        draw()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times), image


def _row(name: str, painted, rendered, repeats: int) -> None:
    (a_ms, a), (b_ms, b) = _timed(painted, repeats), _timed(rendered, repeats)
    diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    print(f"{name:<25} painted {a_ms:6.1f} ms  TinyRenderer {b_ms:6.1f} ms  ({b_ms / a_ms:.1f}x)"
          f"  pixels identical {100 * (diff == 0).mean():.2f} %, within a level "
          f"{100 * (diff <= 1).mean():.2f} %")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    repeats = parser.parse_args().repeats
    cfg = resolve(None, {"walk": {"robot": "thesis10"}})
    off = dataclasses.replace(cfg.vision, paint_ground=False)
    with SceneRenderer(cfg.vision) as p, SceneRenderer(off) as r:
        for w, h in ((640, 480), (320, 240)):
            draw = [lambda s=s, w=w, h=h: s.render((2.0, 0.0), width=w, height=h).rgb
                    for s in (p, r)]
            _row(f"camera {w} x {h}", *draw, repeats)
    worlds = [WalkWorld(cfg.physics, motors(cfg), True) for _ in range(2)]
    try:
        for world in worlds:
            world.add_ball(2.0, 0.0, cfg.vision.ball_radius_m, cfg.walk.ball_mass_kg)
        worlds[0].paint_ground()
        _row("film side view 320 x 240",
             *(lambda s=world: s.render_side(320, 240, **FILM_VIEW) for world in worlds), repeats)
    finally:
        for world in worlds:
            world.close()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
