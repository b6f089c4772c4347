"""Windowed looks (``walk.look_window_radii``): a window of the frame around the ball's
predicted pixel is the frame's crop, the rule sizes it, and a window without the ball falls
back to the whole frame in the same look."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.config.walk import WalkConfig
from biped_cli.experiments.detection import load_reference
from biped_cli.sim import scene
from biped_cli.vision import localization

CFG = VisionConfig()
EYE, TARGET, UP = (0.1, 0.0, 0.55), (1.1, 0.0, 0.42), (0.13, 0.0, 1.0)


@pytest.mark.parametrize("window", [(280, 200, 96, 72), (0, 0, 64, 64), (555, 403, 85, 77)])
def test_a_window_renders_the_frames_crop(window):
    """The off-axis frustum at the frame's pixel scale: each window pixel is the frame's
    (TinyRenderer's texture sampling may differ by a few levels on under 1 % of them)."""
    u0, v0, w, h = window
    with scene.SceneRenderer(CFG) as r:
        full = r.render((2.0, 0.05), eye=EYE, target=TARGET, up=UP)
        win = r.render((2.0, 0.05), eye=EYE, target=TARGET, up=UP, width=w, height=h,
                       window=(u0, v0, CFG.image_width, CFG.image_height))
    crop = (slice(v0, v0 + h), slice(u0, u0 + w))
    diff = np.abs(win.rgb.astype(int) - full.rgb[crop].astype(int)).max(axis=2)
    assert win.rgb.shape == (h, w, 3)
    assert (diff == 0).mean() > 0.99 and diff.max() <= 8
    assert np.abs(win.depth - full.depth[crop]).max() < 1e-6
    assert np.array_equal(win.ball_mask, full.ball_mask[crop])


def _eyes(config, ball_x: float, **walk):
    from biped_cli.locomotion.eyes import Eyes
    from biped_cli.locomotion.walking import motors
    from biped_cli.sim.walkworld import WalkWorld

    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, **walk))
    world = WalkWorld(config.physics, motors(config), True)
    world.add_ball(ball_x, 0.0, config.vision.ball_radius_m, config.walk.ball_mass_kg)
    return world, Eyes(config, world, load_reference(config.vision))


def _look(world, eyes, guess_x: float):
    from biped_cli.locomotion.eyes import hip_estimate

    q, pitch = world.joint_angles_rad(), world.torso_pitch()[0]
    leg = {j: q[f"left_{j}"] for j in ("hip_pitch", "knee_pitch", "ankle_pitch")}
    hip_x, hip_z = hip_estimate(world, 0.0, pitch, leg)
    return eyes.look(0.0, hip_x, hip_z, pitch, guess_x), (hip_x, hip_z, pitch)


def test_the_window_is_sized_by_the_rule_around_the_predicted_ball(config):
    """Centred on the predicted pixel, radii x the predicted radius + 2 margins across, held
    within (min, max) px and the frame; no rule or no estimate: the whole frame."""
    world, eyes = _eyes(config, 2.5, look_window_radii=6.0, look_window_margin_px=10,
                        look_window_px=(40, 400))
    try:
        cfg = eyes.far_cfg
        view, proj = scene.camera_matrices(cfg, eyes._estimated_camera(*_look(world, eyes,
                                                                              2.5)[1]))
        ball = (2.5, 0.0, cfg.ball_radius_m)
        u0, v0, w, h = eyes.window(cfg, view, proj, ball)
        u, v = localization.project(ball, view, proj, cfg.image_width, cfg.image_height)
        assert abs(u0 + w / 2 - u) <= 1
        # near the frame's top edge here: held inside the frame, the ball still in the window
        assert v0 == 0 if v < h / 2 else abs(v0 + h / 2 - v) <= 1
        assert v0 <= v <= v0 + h
        # the predicted radius: focal length (px) x R / the ball's depth along the axis
        depth = -(view @ np.append(ball, 1.0))[2]
        r_px = cfg.image_height / 2 / math.tan(math.radians(cfg.fov_deg) / 2) * (
            cfg.ball_radius_m / depth)
        assert w == h == math.ceil(6.0 * r_px + 20)
        eyes.window_rule = (6.0, 10, (40, 60))
        assert eyes.window(cfg, view, proj, ball)[2] == 60
        eyes.window_rule = (0.0, 10, (40, 400))
        assert eyes.window(cfg, view, proj, ball) is None
        eyes.window_rule = (6.0, 10, (40, 400))
        assert eyes.window(cfg, view, proj, None) is None
    finally:
        eyes.close()
        world.close()


def test_a_windowed_look_finds_the_ball_where_the_whole_frame_does(config):
    """The window's find, mapped back to frame pixels, ranges the ball as the whole frame's
    does; a window put where the ball is not falls back to the whole frame and finds it."""
    found = {}
    for radii in (0.0, 6.0):
        world, eyes = _eyes(config, 1.5, look_window_radii=radii)
        try:
            found[radii] = _look(world, eyes, 1.5)[0]
            if radii:  # a tight window predicted 0.4 m beyond the ball misses it
                eyes.window_rule = (2.0, 0, (16, 320))
                astray = _look(world, eyes, 1.9)[0]
        finally:
            eyes.close()
            world.close()
    whole, windowed = found[0.0], found[6.0]
    assert whole.found and whole.window_px is None
    assert windowed.found and windowed.window_px is not None
    assert windowed.frame.shape == whole.frame.shape
    assert abs(windowed.ball_x_est_m - whole.ball_x_est_m) < 0.01
    assert astray.found and astray.window_px is None
    assert abs(astray.ball_x_est_m - whole.ball_x_est_m) < 1e-9


def test_a_window_bounds_the_wrong_way_round_are_refused():
    problems = dataclasses.replace(WalkConfig(), look_window_px=(300, 100)).validate()
    assert any("walk.look_window_px" in p for p in problems)
