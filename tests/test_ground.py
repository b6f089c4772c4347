"""The painted ground (``vision.paint_ground``, ``sim.ground``): the camera scene's and the
side view's grass drawn in closed form are TinyRenderer's pixels, depths and segmentation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from biped_cli.config import resolve
from biped_cli.config.vision import VisionConfig
from biped_cli.sim import ground, scene

PAINTED, RENDERED = VisionConfig(), VisionConfig(paint_ground=False)
CAMERAS = [  # eye, target, frame size: the torso camera's kind of view, far and near, turned
    ((0.1, 0.0, 0.55), (1.1, 0.0, 0.42), (640, 480)),
    ((2.3, -0.4, 0.5), (4.0, 0.3, 0.0), (320, 240)),
    ((-1.0, 0.6, 0.8), (0.2, -0.2, 0.0), (200, 150)),
]


def _same_pixels(a: np.ndarray, b: np.ndarray) -> None:
    diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    assert (diff == 0).mean() > 0.9  # a level less where texel x light is an integer, by rounding
    assert (diff <= 1).mean() > 0.995  # a texel boundary taken the other way
    assert diff.max() <= 10  # and then only the neighbouring texel's colour


@pytest.mark.parametrize("eye, target, size", CAMERAS)
def test_the_painted_ground_is_the_renderers(eye, target, size):
    w, h = size
    with scene.SceneRenderer(PAINTED) as p, scene.SceneRenderer(RENDERED) as r:
        a, b = (s.render((target[0], target[1] + 0.1), eye=eye, target=target, up=(0, 0, 1),
                         width=w, height=h, distractors=True) for s in (p, r))
    _same_pixels(a.rgb, b.rgb)
    assert np.array_equal(a.segmentation, b.segmentation)
    assert np.array_equal(a.ball_mask, b.ball_mask) and a.ball_mask.any()
    assert np.abs(a.depth - b.depth).max() < 1e-6


def test_a_painted_window_is_the_renderers_window():
    eye, target, _ = CAMERAS[0]
    kw = dict(eye=eye, target=target, up=(0.13, 0.0, 1.0), width=96, height=72,
              window=(280, 200, 640, 480))
    with scene.SceneRenderer(PAINTED) as p, scene.SceneRenderer(RENDERED) as r:
        a, b = p.render((2.0, 0.05), **kw), r.render((2.0, 0.05), **kw)
    _same_pixels(a.rgb, b.rgb)
    assert np.array_equal(a.segmentation, b.segmentation)


def test_a_frame_looking_over_the_ground_keeps_the_renderers_sky():
    """Beyond the far plane and above the horizon nothing is painted (white, as rendered)."""
    kw = dict(eye=(0.0, 0.0, 0.6), target=(5.0, 0.0, 0.7), up=(0, 0, 1), width=160, height=120)
    with scene.SceneRenderer(PAINTED) as p, scene.SceneRenderer(RENDERED) as r:
        a, b = p.render(None, **kw), r.render(None, **kw)
    assert (a.segmentation == -1).mean() > 0.3
    _same_pixels(a.rgb, b.rgb)
    assert np.array_equal(a.segmentation, b.segmentation)


def test_the_shading_factor_follows_the_light():
    """Straight overhead: ambient + diffuse + specular; grazing: ambient; below: ambient."""
    assert ground.intensity((0, 0, 5), 0.6, 0.35, 0.05) == pytest.approx(1.0)
    assert ground.intensity((1, 0, 0), 0.7, 0.35, 0.0) == pytest.approx(0.7)
    assert ground.intensity((0, 1, -1), 0.6, 0.35, 0.05) == pytest.approx(0.6)


@pytest.mark.parametrize("view", [dict(distance_m=2.0, azimuth_deg=-50.0, ahead_m=0.5),
                                  dict(distance_m=3.0, azimuth_deg=-80.0, ahead_m=1.0)])
def test_the_painted_side_view_is_the_renderers(view):
    from biped_cli.locomotion.walking import motors
    from biped_cli.sim.walkworld import WalkWorld

    cfg = resolve(None, {"walk": {"robot": "thesis10"}})
    worlds = [WalkWorld(cfg.physics, motors(cfg), True) for _ in range(2)]
    try:
        for w in worlds:
            w.add_ball(1.5, 0.0, cfg.vision.ball_radius_m, cfg.walk.ball_mass_kg)
        worlds[0].paint_ground()
        a, b = (w.render_side(160, 120, **view) for w in worlds)
    finally:
        for w in worlds:
            w.close()
    _same_pixels(a, b)


def test_painting_can_be_switched_off():
    cfg = dataclasses.replace(PAINTED, paint_ground=False)
    with scene.SceneRenderer(cfg) as r:
        assert r.painted is None
