"""Monocular ranging (biped_cli.vision.ranging): hand-checked geometry, the cue fusion, rendered
balls against their placed position, the depth buffer's label, and the walk's look."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError
from biped_cli.experiments.detection import load_reference, run_detection
from biped_cli.sim import scene
from biped_cli.vision import features, localization, ranging

CFG = VisionConfig()
R = CFG.ball_radius_m


def _looking_at(ground_m: float, height_m: float = 0.95, yaw: float = 0.0):
    """A camera at (0, 0, height) whose optical axis passes through a ball ground_m ahead."""
    p = math.atan2(height_m - R, ground_m)
    f = (math.cos(p) * math.cos(yaw), math.cos(p) * math.sin(yaw), -math.sin(p))
    up = (math.sin(p) * math.cos(yaw), math.sin(p) * math.sin(yaw), math.cos(p))
    cam = scene.CameraPose((0.0, 0.0, height_m), f, up, "test")
    return cam, *scene.camera_matrices(CFG, cam)


def _focal() -> float:
    return 0.5 * CFG.image_height / math.tan(math.radians(CFG.fov_deg) / 2)


@pytest.mark.parametrize("ground_m", [0.8, 2.0, 3.7])
def test_a_ball_on_the_optical_axis_is_ranged_exactly_by_both_cues(ground_m):
    """On the axis the outline is a circle centred on the principal point, of radius
    f R / sqrt(D^2 - R^2): both cues must give D, and the world point is the ball's centre."""
    _, view, proj = _looking_at(ground_m)
    d = math.hypot(ground_m, 0.95 - R)
    b = _focal() * R / math.sqrt(d * d - R * R)
    pp = localization.principal_point(CFG.image_width, CFG.image_height)
    out = ranging.range_ball(pp, b, view, proj, CFG.image_width, CFG.image_height, CFG)
    assert out.method == ranging.CAMERA_MODEL and out.cue == "size+ground"
    assert out.size_range_m == pytest.approx(d, rel=1e-6)
    assert out.ground_range_m == pytest.approx(d, rel=1e-6)
    assert out.world_xyz_m == pytest.approx((ground_m, 0.0, R), abs=1e-6)
    # the fused standard deviation is below either cue's
    assert out.sigma_m < min(out.size_sigma_m, out.ground_sigma_m)


def test_the_size_cue_off_the_axis_uses_the_minor_semi_axis():
    """A sphere at t off the axis images with minor semi-axis f R / sqrt(Z^2 - R^2), Z = D cos t."""
    _, view, _ = _looking_at(2.0)
    axis = -np.linalg.inv(view)[:3, 2]
    t = math.radians(25.0)
    side = np.cross(axis, (0.0, 0.0, 1.0))
    ray = math.cos(t) * axis + math.sin(t) * side / np.linalg.norm(side)
    for d in (0.7, 1.9, 4.2):
        z = d * math.cos(t)
        b = _focal() * R / math.sqrt(z * z - R * R)
        got, sigma = ranging.size_cue(b, ray, view, _focal(), CFG)
        assert got == pytest.approx(d, rel=1e-6) and 0 < sigma < 0.1 * d


def test_the_ground_cue_error_grows_with_distance():
    sig = []
    for g in (0.8, 2.0, 3.7):
        _, view, proj = _looking_at(g)
        pp = localization.principal_point(CFG.image_width, CFG.image_height)
        rng, s = ranging.ground_cue(*pp, 20.0, view, proj, CFG.image_width, CFG.image_height,
                                    CFG)
        assert rng == pytest.approx(math.hypot(g, 0.95 - R), rel=1e-6)
        sig.append(s / rng)
    assert sig[0] < sig[1] < sig[2]


def test_cues_that_disagree_are_not_averaged():
    """A ball that looks twice as big as one on the ground there (lifted, or mis-sized):
    the cue the error model trusts more is kept alone, and the answer says so."""
    _, view, proj = _looking_at(1.5)
    d = math.hypot(1.5, 0.95 - R)
    b = 2.0 * _focal() * R / math.sqrt(d * d - R * R)
    pp = localization.principal_point(CFG.image_width, CFG.image_height)
    out = ranging.range_ball(pp, b, view, proj, CFG.image_width, CFG.image_height, CFG)
    assert out.cue.endswith("(cues disagree)")
    kept = out.size_range_m if out.cue.startswith("size") else out.ground_range_m
    assert out.range_m == kept


def test_one_cue_only_and_a_ray_above_the_horizon():
    _, view, proj = _looking_at(2.0)
    pp = localization.principal_point(CFG.image_width, CFG.image_height)
    only = ranging.range_ball(pp, 20.0, view, proj, CFG.image_width, CFG.image_height,
                              replace(CFG, ranging_cues="ground"))
    assert only.cue == "ground" and only.size_range_m is None
    # a pixel at the top of the frame of a camera looking level: the ray never meets the ground
    cam = scene.CameraPose((0.0, 0.0, 0.95), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), "level")
    view, proj = scene.camera_matrices(CFG, cam)
    out = ranging.range_ball((320.0, 10.0), 15.0, view, proj, 640, 480, CFG)
    assert out.cue == "size" and out.ground_range_m is None


def test_depth_ranging_needs_a_depth_buffer():
    _, view, proj = _looking_at(2.0)
    with pytest.raises(ConfigError, match="depth buffer") as info:
        ranging.range_ball((320.0, 239.0), 20.0, view, proj, 640, 480,
                           replace(CFG, ranging="depth"))
    assert "\n" not in str(info.value)


def test_bad_ranging_settings_are_named():
    bad = replace(CFG, ranging="sonar", ranging_cues="smell", ranging_radius_sigma=0.0)
    problems = " ".join(bad.validate())
    assert "vision.ranging is 'sonar'" in problems and "vision.ranging_cues" in problems
    assert "vision.ranging_radius_sigma must be > 0" in problems


@pytest.fixture(scope="module")
def rendered():
    """Eight rendered balls, 0.8-3.2 m, across the view, frontal and tumbled, detected."""
    cfg = replace(CFG, camera_pitch_deg=32.0)
    cam = scene.default_camera(cfg)
    ref = features.prepare_reference(load_reference(cfg), cfg)
    rng = np.random.default_rng(19)
    out = []
    with scene.SceneRenderer(cfg, cam) as r:
        for k, (d, b) in enumerate(((0.8, 10), (1.2, -20), (1.6, 25), (2.0, 0), (2.4, -15),
                                    (2.8, 12), (3.0, -5), (3.2, 8))):
            xy = (cam.eye[0] + d * math.cos(math.radians(b)), d * math.sin(math.radians(b)))
            q = rng.normal(size=4)
            shot = r.render(xy, 40.0 * k,
                            orientation_xyzw=None if k % 2 else (q / np.linalg.norm(q)).tolist())
            out.append((shot, features.detect(ref, shot.bgr, cfg)))
    return cfg, out


def test_rendered_balls_are_ranged_within_a_few_percent(rendered):
    """Measured (benchmarks/bench_ranging.py): median 0.6 %, p95 1.8 %; the bars here are
    wide so that they check the method, not one draw."""
    cfg, shots = rendered
    errs = []
    for shot, det in shots:
        if det is None:  # detection's own rate is tests/test_vision*.py's business
            continue
        assert det.radius_source == "outline"
        h, w = shot.depth.shape
        r = ranging.range_ball(det.centre_px, det.radius_px, shot.view, shot.projection, w, h,
                               cfg)
        true = np.hypot(*np.subtract(shot.ball_xy, shot.camera.eye[:2]))
        est = np.hypot(*np.subtract(r.world_xyz_m[:2], shot.camera.eye[:2]))
        errs.append(abs(est - true) / true)
    assert len(errs) >= 6 and np.median(errs) < 0.02 and max(errs) < 0.05, errs


def test_the_size_cue_alone_holds_without_any_pose(rendered):
    """Apparent size needs only the intrinsics: a camera 5 deg off in pitch does not move it."""
    cfg, shots = rendered
    errs = []
    for shot, det in [(s, d) for s, d in shots if d is not None]:
        h, w = shot.depth.shape
        cam = shot.camera
        p = math.asin(-cam.forward[2]) + math.radians(5.0)
        wrong = scene.CameraPose(cam.eye, (math.cos(p), 0.0, -math.sin(p)),
                                 (math.sin(p), 0.0, math.cos(p)), "wrong")
        view, proj = scene.camera_matrices(cfg, wrong)
        r = ranging.range_ball(det.centre_px, det.radius_px, view, proj, w, h,
                               replace(cfg, ranging_cues="size"))
        true = np.linalg.norm(np.subtract((*shot.ball_xy, R), cam.eye))
        errs.append(abs(r.range_m - true) / true)
    assert np.median(errs) < 0.03, errs


def test_detect_labels_the_depth_buffer_an_idealised_sensor(tmp_path):
    cam = {"source": "default"}
    cam_run = run_detection(CFG, (1.6, 0.2), 0.0, tmp_path / "c", camera_params=cam)
    depth_run = run_detection(replace(CFG, ranging="depth"), (1.6, 0.2), 0.0, tmp_path / "d",
                              camera_params=cam)
    a, b = cam_run["localization"], depth_run["localization"]
    assert a["method"] == "camera model" and not a["idealised_sensor"]
    assert b["method"] == "depth buffer" and b["idealised_sensor"]
    assert a["ranging"]["cue"] == "size+ground" and b["ranging"]["cue"] == "depth"
    assert cam_run["ground_truth"]["world_error_m"] < 0.05
    assert depth_run["ground_truth"]["world_error_m"] < 0.01
    dx, dy = cam_run["ground_truth"]["world_error_xy_m"]
    assert math.hypot(dx, dy) == pytest.approx(cam_run["ground_truth"]["world_error_m"])


def test_the_walks_look_records_its_ranging_error(config):
    """Eyes.look at standing: the ball 1.5 m ahead, ranged from the robot's own pose estimate;
    the look says by how much it was off (estimate minus truth)."""
    from biped_cli.locomotion.eyes import Eyes, hip_estimate
    from biped_cli.locomotion.walking import motors
    from biped_cli.sim.walkworld import WalkWorld

    with WalkWorld(config.physics, motors(config), True) as world:
        world.add_ball(1.5, 0.0, R, config.walk.ball_mass_kg)
        eyes = Eyes(config, world, load_reference(config.vision))
        try:
            q = world.joint_angles_rad()
            pitch = world.torso_pitch()[0]
            leg = {j: q[f"left_{j}"] for j in ("hip_pitch", "knee_pitch", "ankle_pitch")}
            hip_x, hip_z = hip_estimate(world, 0.0, pitch, leg)
            look = eyes.look(0.0, hip_x, hip_z, pitch, 1.5)
        finally:
            eyes.close()
    assert look.found and look.ranging == "camera model: size+ground"
    assert look.ball_x_error_m == pytest.approx(look.ball_x_est_m - look.ball_x_true_m)
    assert look.range_error_m == pytest.approx(look.range_est_m - look.range_true_m)
    assert abs(look.range_error_m) < 0.03 * look.range_true_m
    assert set(look.errors()) >= {"ball_x_error_m", "range_error_m", "ranging"}
    assert look.camera_est.source == "estimated" and look.camera_true.source == "true"
