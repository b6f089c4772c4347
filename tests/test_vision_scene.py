"""The rendered scene: camera pose, projection and localization, assets, reference image."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError, ModelError
from biped_cli.experiments.detection import REFERENCE_PATH
from biped_cli.sim import scene, scene_assets
from biped_cli.vision import localization

CFG = VisionConfig()


@pytest.fixture(scope="module")
def renderer():
    with scene.SceneRenderer(CFG, scene.default_camera(CFG)) as r:
        yield r


def test_default_camera_pose_is_the_documented_one():
    cam = scene.default_camera(CFG)
    assert cam.eye == (CFG.camera_forward_m, 0.0, CFG.camera_height_m)
    p = math.radians(CFG.camera_pitch_deg)
    assert np.allclose(cam.forward, (math.cos(p), 0.0, -math.sin(p)))
    assert abs(np.dot(cam.forward, cam.up)) < 1e-12


def test_project_and_pixel_ray_round_trip():
    cam = scene.default_camera(CFG)
    view, proj = scene.camera_matrices(CFG, cam)
    point = np.array([1.7, -0.4, 0.0])
    u, v = localization.project(point, view, proj, CFG.image_width, CFG.image_height)
    back = localization.localize_on_plane(u, v, view, proj, CFG.image_width, CFG.image_height, 0.0)
    assert np.allclose(back, point, atol=1e-6)
    # The optical axis goes through the image centre.
    centre = localization.project(np.add(cam.eye, cam.forward), view, proj, CFG.image_width,
                           CFG.image_height)
    assert np.allclose(centre, localization.principal_point(CFG.image_width, CFG.image_height))


def test_ray_parallel_to_plane_or_behind_has_no_ground_point():
    cfg = VisionConfig(camera_pitch_deg=-30.0)  # looking up: the centre ray never lands
    view, proj = scene.camera_matrices(cfg, scene.default_camera(cfg))
    assert localization.localize_on_plane(320.0, 239.0, view, proj, 640, 480, 0.0) is None


def test_depth_localization_finds_the_ball_centre(renderer):
    shot = renderer.render((1.2, 0.3), 45.0)
    vs, us = np.nonzero(shot.ball_mask)
    c = localization.localize_from_depth(us.mean(), vs.mean(), shot.depth, shot.view,
                                  shot.projection, CFG.ball_radius_m)
    assert math.hypot(c[0] - 1.2, c[1] - 0.3) < 0.01 and abs(c[2] - CFG.ball_radius_m) < 0.01


def test_distance_from_robot_is_ground_distance():
    assert localization.distance_from_robot((3.0, 4.0)) == 5.0
    assert localization.distance_from_robot((1.0, 1.0), (1.0, 0.0)) == 1.0


def test_render_returns_aligned_buffers(renderer):
    shot = renderer.render((1.0, 0.0), 0.0)
    h, w = CFG.image_height, CFG.image_width
    assert shot.rgb.shape == (h, w, 3) and shot.rgb.dtype == np.uint8
    assert shot.depth.shape == shot.segmentation.shape == shot.ball_mask.shape == (h, w)
    assert 0.0 <= shot.depth.min() and shot.depth.max() <= 1.0
    assert shot.view.shape == shot.projection.shape == (4, 4)
    assert np.array_equal(shot.bgr, shot.rgb[..., ::-1])
    # The ball is nearer than the ground behind it.
    assert shot.depth[shot.ball_mask].mean() < np.median(shot.depth[~shot.ball_mask])


def test_in_plane_rotation_turns_the_image_not_the_ball_position(renderer):
    a, b = renderer.render((1.0, 0.0), 0.0), renderer.render((1.0, 0.0), 90.0)
    iou = (a.ball_mask & b.ball_mask).sum() / (a.ball_mask | b.ball_mask).sum()
    assert iou > 0.97  # same disc, up to the sphere mesh's facets
    assert not np.array_equal(a.rgb[a.ball_mask], b.rgb[b.ball_mask])


@pytest.mark.parametrize("xy", [(-1.0, 0.0), (1.0, 3.0), (0.05, 0.0), (40.0, 0.0)])
def test_ball_outside_view_raises_config_error(renderer, xy):
    with pytest.raises(ConfigError, match="outside the camera's view") as info:
        renderer.render(xy, 0.0)
    assert "\n" not in str(info.value)


def test_camera_pose_read_from_urdf_camera_link(tmp_path):
    urdf = tmp_path / "robot.urdf"
    urdf.write_text("""<robot name="r">
  <link name="base"><visual><origin xyz="0 0 0.5"/><geometry><box size="0.2 0.2 1.0"/>
  </geometry></visual><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1"
  iyz="0" izz="1"/></inertial></link>
  <link name="camera_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0"
  iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="cam" type="fixed"><parent link="base"/><child link="camera_link"/>
  <origin xyz="0.1 0 0.9" rpy="0 0.5 0"/></joint>
</robot>""")
    cam = scene.camera_from_urdf(urdf)
    # The base box's bottom is put on the ground (PyBullet pads AABBs by about 1 mm).
    assert np.allclose(cam.eye, (0.1, 0.0, 0.9), atol=3e-3)
    assert np.allclose(cam.forward, (math.cos(0.5), 0.0, -math.sin(0.5)), atol=1e-6)
    assert cam.source.startswith("urdf:")


def test_urdf_without_camera_link_raises_model_error(tmp_path):
    urdf = tmp_path / "robot.urdf"
    urdf.write_text('<robot name="r"><link name="base"><inertial><mass value="1"/><inertia '
                    'ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>'
                    '<link name="arm"/><joint name="j" type="fixed"><parent link="base"/>'
                    '<child link="arm"/></joint></robot>')
    with pytest.raises(ModelError, match="camera_link"):
        scene.camera_from_urdf(urdf)


def test_panel_pattern_has_12_pentagons_and_20_hexagons():
    v, f = scene_assets.icosahedron_vertices(), scene_assets.icosahedron_face_centres()
    assert v.shape == (12, 3) and f.shape == (20, 3)
    assert (scene_assets.panel_shade(v) < 50).all()  # pentagon centres are black
    assert (scene_assets.panel_shade(f) > 200).all()  # hexagon centres are white
    # A quarter of a ball is roughly 12 * pentagon / total: the black share is about 28 %.
    rng = np.random.default_rng(0)
    d = rng.normal(size=(20000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    black = (scene_assets.panel_shade(d) < 50).mean()
    assert 0.2 < black < 0.35


def test_shipped_reference_is_regenerable(renderer):
    shipped = cv2.imread(str(REFERENCE_PATH), cv2.IMREAD_UNCHANGED)
    fresh = scene.render_reference(CFG, renderer)
    assert shipped is not None and shipped.shape == fresh.shape and shipped.shape[2] == 4
    assert np.abs(shipped.astype(int) - fresh.astype(int)).mean() < 1.0


def test_sphere_centre_pixel_undoes_the_off_axis_outline_shift(renderer):
    shot = renderer.render((0.9, 0.55), 0.0)  # well off the optical axis
    vs, us = np.nonzero(shot.ball_mask)
    true = localization.project((0.9, 0.55, CFG.ball_radius_m), shot.view, shot.projection,
                                CFG.image_width, CFG.image_height)
    # The outline's centre lies farther from the image centre than the ball centre's pixel ...
    c = np.array(localization.principal_point(CFG.image_width, CFG.image_height))
    assert np.linalg.norm((us.mean(), vs.mean()) - c) > np.linalg.norm(np.subtract(true, c)) + 0.5
    # ... and the correction brings it back.
    fixed = localization.sphere_centre_pixel(us.mean(), vs.mean(), np.sqrt(len(us) / np.pi),
                                             shot.projection, CFG.image_width, CFG.image_height)
    assert np.hypot(*np.subtract(fixed, true)) < 0.5
    # On the optical axis nothing moves.
    mid = localization.sphere_centre_pixel(c[0], c[1], 30.0, shot.projection, CFG.image_width,
                                           CFG.image_height)
    assert np.allclose(mid, c)


def test_shipped_scene_assets_are_what_write_assets_makes(tmp_path):
    """biped_cli/data's ball and ground files rebuild exactly (PNGs: the same pixels)."""
    written = scene_assets.write_assets(tmp_path)
    for name, path in written.items():
        shipped = scene_assets.DATA_DIR / name
        if name.endswith(".png"):
            assert np.array_equal(cv2.imread(str(path), cv2.IMREAD_UNCHANGED),
                                  cv2.imread(str(shipped), cv2.IMREAD_UNCHANGED)), name
        else:
            assert path.read_bytes() == shipped.read_bytes(), name


def test_a_ball_well_in_view_is_inside_the_margin_and_so_in_view():
    cfg = VisionConfig()
    camera = scene.robot_camera(cfg)
    view, proj = scene.camera_matrices(cfg, camera)
    seen = [y for y in np.arange(0.0, 3.0, 0.01)
            if scene.in_view(cfg, camera, view, proj, (2.0, y))]
    well = [y for y in seen if scene.well_in_view(cfg, view, proj, (2.0, y))]
    assert seen[0] == 0.0 and well[0] == 0.0  # straight ahead at 2 m: both
    assert max(well) < max(seen)  # the margin: the frame's last offsets are not well in view
    assert not scene.well_in_view(cfg, view, proj, (2.0, 3.0))
    assert all(scene.well_in_view(cfg, view, proj, (2.0, y)) is False
               for y in np.arange(0.0, 3.0, 0.01) if y not in seen)
