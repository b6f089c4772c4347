"""Headless PyBullet scene the torso camera sees: grass ground and a textured soccer ball.

The camera pose comes from the ``camera_link`` of the robot model (the shipped URDF unless
another is given): the link's +x axis is the optical axis, its +z axis is image-up, and the
robot is placed so its lowest point touches the ground. ``VisionConfig`` documents a default
pose (``camera_height_m`` high, ``camera_forward_m`` ahead of the robot origin, looking along
+x, pitched ``camera_pitch_deg`` down) for photos of a known camera. The robot itself is not
drawn: its legs would only occlude the lower edge of the view. The ground is painted in closed
form by ``sim.ground`` (``vision.paint_ground``), the same pixels as the renderer's.

Ball orientation: a pentagon faces the camera and ``rotation_deg`` turns the ball about the
line of sight, i.e. an in-plane rotation of its image (thesis 5.2: SURF is in-plane
rotation invariant).
"""

# size: the camera scene's one renderer and the camera geometry it draws with

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped_cli.config.vision import VisionConfig
from biped_cli.errors import ConfigError, ModelError
from biped_cli.sim import ground as painted_ground
from biped_cli.sim import scene_assets
from biped_cli.sim.client import connect, pybullet
from biped_cli.sim.model import resolve_urdf
from biped_cli.vision.localization import project

CAMERA_LINK = "camera_link"


@dataclass(frozen=True)
class CameraPose:
    """Where the camera is (world metres) and where it looks (unit vectors)."""

    eye: tuple[float, float, float]
    forward: tuple[float, float, float]
    up: tuple[float, float, float]
    source: str  # "urdf:<path>" or "default"


@dataclass(frozen=True)
class RenderedScene:
    """One rendered camera frame with everything needed to check and localize."""

    rgb: np.ndarray  # (H, W, 3) uint8, RGB order
    depth: np.ndarray  # (H, W) float32 OpenGL depth buffer in [0, 1]
    segmentation: np.ndarray  # (H, W) int32 body id per pixel, -1 for background
    ball_mask: np.ndarray  # (H, W) bool
    view: np.ndarray  # (4, 4) view matrix (acts on column vectors)
    projection: np.ndarray  # (4, 4) projection matrix
    camera: CameraPose
    ball_xy: tuple[float, float] | None
    rotation_deg: float

    @property
    def bgr(self) -> np.ndarray:
        """The frame in OpenCV's BGR channel order."""
        return np.ascontiguousarray(self.rgb[..., ::-1])


def default_camera(cfg: VisionConfig) -> CameraPose:
    """The documented default torso-camera pose: robot at the origin, facing +x."""
    p = math.radians(cfg.camera_pitch_deg)
    return CameraPose(eye=(cfg.camera_forward_m, 0.0, cfg.camera_height_m),
                      forward=(math.cos(p), 0.0, -math.sin(p)),
                      up=(math.sin(p), 0.0, math.cos(p)), source="default")


def camera_from_urdf(urdf_path: Path) -> CameraPose:
    """The pose of the URDF's camera_link with the robot standing at the origin."""
    client = connect()
    try:
        try:
            body = client.loadURDF(str(urdf_path), useFixedBase=True)
        except pybullet.error as exc:
            raise ModelError(f"cannot load robot model {urdf_path}: {exc}") from None
        links = {client.getJointInfo(body, j)[12].decode(): j
                 for j in range(client.getNumJoints(body))}
        if CAMERA_LINK not in links:
            raise ModelError(f"robot model {urdf_path} has no link named {CAMERA_LINK}")
        lowest = min(client.getAABB(body, j)[0][2] for j in range(-1, client.getNumJoints(body)))
        pos, orn = client.getLinkState(body, links[CAMERA_LINK], computeForwardKinematics=True)[4:6]
    finally:
        client.disconnect()
    rot = np.asarray(pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)
    eye = (pos[0], pos[1], pos[2] - lowest)
    return CameraPose(eye=tuple(float(v) for v in eye), forward=tuple(rot[:, 0].tolist()),
                      up=tuple(rot[:, 2].tolist()), source=f"urdf:{urdf_path}")


def robot_camera(cfg: VisionConfig, urdf_path: Path | None = None) -> CameraPose:
    """The camera pose of the robot model (default: the shipped URDF)."""
    return camera_from_urdf(Path(urdf_path) if urdf_path is not None else resolve_urdf(None))


def in_view(cfg: VisionConfig, camera: CameraPose, view, proj, ball_xy) -> bool:
    """Whether the ball's centre at ``ball_xy`` projects inside the camera image.

    Not ``well_in_view``: this asks whether a ball is in the frame at all (the walk's refusal
    before it starts, from the true camera), that one where a look should find it."""
    centre = (float(ball_xy[0]), float(ball_xy[1]), cfg.ball_radius_m)
    px = project(centre, view, proj, cfg.image_width, cfg.image_height)
    near = np.linalg.norm(np.subtract(centre, camera.eye)) < cfg.ball_radius_m + cfg.near_m
    return px is not None and not near and (0 <= px[0] < cfg.image_width
                                            and 0 <= px[1] < cfg.image_height)


#: a ball a look expects to find lies this share of the image height inside every edge
VIEW_MARGIN = 0.1


def well_in_view(cfg: VisionConfig, view, proj, ball_xy) -> bool:
    """Whether a ball centred above ``ball_xy`` projects ``VIEW_MARGIN`` inside the image's
    edges: where a look should find it (both walks' ``expected_in_view``, from the camera
    the robot estimates)."""
    px = project((float(ball_xy[0]), float(ball_xy[1]), cfg.ball_radius_m), view, proj,
                 cfg.image_width, cfg.image_height)
    margin = VIEW_MARGIN * cfg.image_height
    return px is not None and bool(margin <= px[0] <= cfg.image_width - margin
                                   and margin <= px[1] <= cfg.image_height - margin)


def ball_in_view(cfg: VisionConfig, ball_xy) -> bool:
    """Whether the torso camera would see a ball centred above ``ball_xy``."""
    camera = robot_camera(cfg)
    view, proj = camera_matrices(cfg, camera)
    return in_view(cfg, camera, view, proj, ball_xy)


def camera_matrices(cfg: VisionConfig, cam: CameraPose) -> tuple[np.ndarray, np.ndarray]:
    """View and projection matrices (4x4, column-vector convention) of a camera pose."""
    target = np.add(cam.eye, cam.forward)
    view = pybullet.computeViewMatrix(cam.eye, target.tolist(), cam.up)
    proj = pybullet.computeProjectionMatrixFOV(cfg.fov_deg, cfg.image_width / cfg.image_height,
                                               cfg.near_m, cfg.far_m)
    # PyBullet returns column-major flat lists.
    return np.asarray(view).reshape(4, 4).T, np.asarray(proj).reshape(4, 4).T


def window_projection(fov_deg: float, near_m: float, far_m: float, window, size) -> list:
    """PyBullet's (flat, column-major) projection of a window of a frame: ``window`` =
    (u0, v0, frame width, frame height) px, ``size`` = the window's (width, height) px. An
    off-axis frustum at the frame's pixel scale (its vertical ``fov_deg``), so each window
    pixel is the frame's pixel (u0 + u, v0 + v); rows count down from the top."""
    (u0, v0, frame_w, frame_h), top = window, near_m * math.tan(math.radians(fov_deg) / 2.0)
    px, right = 2.0 * top / frame_h, top * frame_w / frame_h  # a pixel on the near plane
    return list(pybullet.computeProjectionMatrix(-right + u0 * px, -right + (u0 + size[0]) * px,
                                                 top - (v0 + size[1]) * px, top - v0 * px,
                                                 near_m, far_m))


def _look_rotation(axis: np.ndarray, roll_deg: float) -> list[float]:
    """Quaternion turning the ball's pentagon direction onto axis, then rolling about it."""
    pentagon = scene_assets.icosahedron_vertices()[0]
    a = np.cross(pentagon, axis)
    s, c = np.linalg.norm(a), float(np.dot(pentagon, axis))
    q_align = [0.0, 0.0, 0.0, 1.0] if s < 1e-9 else \
        pybullet.getQuaternionFromAxisAngle((a / s).tolist(), math.atan2(s, c))
    q_roll = pybullet.getQuaternionFromAxisAngle(axis.tolist(), math.radians(roll_deg))
    return list(pybullet.multiplyTransforms((0, 0, 0), q_roll, (0, 0, 0), q_align)[1])


class SceneRenderer:
    """Owns one headless PyBullet client with the ground and the ball loaded once."""

    def __init__(self, cfg: VisionConfig, camera: CameraPose | None = None):
        self.cfg = cfg
        self.camera = camera or robot_camera(cfg)
        self.view, self.proj = camera_matrices(cfg, self.camera)
        paths = scene_assets.ensure_assets()
        self.client = connect()
        c = self.client
        ground_vis = c.createVisualShape(pybullet.GEOM_MESH,
                                         fileName=str(paths[scene_assets.GROUND_MESH]))
        self.ground = c.createMultiBody(0, -1, ground_vis, (0, 0, 0))
        c.changeVisualShape(self.ground, -1, rgbaColor=(1, 1, 1, 1),
                            textureUniqueId=c.loadTexture(str(paths[scene_assets.GROUND_TEXTURE])))
        self.painted = painted_ground.scene_ground() if cfg.paint_ground else None
        r = cfg.ball_radius_m
        ball_vis = c.createVisualShape(pybullet.GEOM_MESH, meshScale=(r, r, r),
                                       fileName=str(paths[scene_assets.BALL_MESH]))
        self.ball = c.createMultiBody(0, -1, ball_vis, (0, 0, -10.0))
        c.changeVisualShape(self.ball, -1, rgbaColor=(1, 1, 1, 1),
                            textureUniqueId=c.loadTexture(str(paths[scene_assets.BALL_TEXTURE])))
        # Things that are not a ball, for the "no ball here" checks: a white field line, a
        # dark box and a white box (high contrast, so they become candidate regions).
        self.distractors = []
        for half, colour, pos in (((0.03, 1.5, 0.003), (1, 1, 1, 1), (1.15, 0.0, 0.003)),
                                  ((0.1, 0.1, 0.1), (0.15, 0.15, 0.15, 1), (1.8, -0.5, 0.1)),
                                  ((0.08, 0.08, 0.08), (0.95, 0.95, 0.95, 1), (1.0, 0.4, 0.08))):
            vis = c.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=colour)
            self.distractors.append((c.createMultiBody(0, -1, vis, (0, 0, -20.0)), pos))

    def close(self) -> None:
        """Disconnect the PyBullet client."""
        self.client.disconnect()

    def __enter__(self) -> SceneRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def check_in_view(self, ball_xy) -> None:
        """Raise ConfigError unless the ball centre projects inside the image."""
        if not in_view(self.cfg, self.camera, self.view, self.proj, ball_xy):
            centre = (float(ball_xy[0]), float(ball_xy[1]))
            raise ConfigError(f"ball at x={centre[0]:.2f} y={centre[1]:.2f} m is outside the "
                              f"camera's view; try e.g. --ball 1.5 0")

    def render(self, ball_xy=None, rotation_deg: float = 0.0, *,
               eye=None, target=None, up=None, width=None, height=None,
               fov_deg=None, ground=True, distractors=False,
               orientation_xyzw=None, light=None, window=None) -> RenderedScene:
        """Render the frame with the ball at ball_xy (None: no ball) rotated in-plane;
        distractors adds a white line and two boxes; orientation_xyzw (a quaternion)
        replaces the pentagon-facing-the-camera orientation; light = (direction towards the
        light, ambient, diffuse, specular) replaces the soft default from above the camera.
        ``window`` = (u0, v0, frame width, frame height), with a custom camera: render only
        the ``width`` x ``height`` px whose top-left pixel is (u0, v0) of that frame, the
        frame's crop (``window_projection``); the scene's matrices are then the window's."""
        cfg, c = self.cfg, self.client
        w, h = width or cfg.image_width, height or cfg.image_height
        view, proj, cam = self.view, self.proj, self.camera
        if eye is not None:  # a custom camera, e.g. the reference close-up
            view = np.asarray(pybullet.computeViewMatrix(eye, target, up)).reshape(4, 4).T
            fov = fov_deg or cfg.fov_deg
            proj = np.asarray(pybullet.computeProjectionMatrixFOV(fov, w / h, cfg.near_m, cfg.far_m)
                              if window is None else window_projection(
                                  fov, cfg.near_m, cfg.far_m, window, (w, h))).reshape(4, 4).T
            cam = CameraPose(tuple(eye), tuple(np.subtract(target, eye)), tuple(up), "custom")
        elif ball_xy is not None:
            self.check_in_view(ball_xy)
        paint = ground and self.painted is not None  # then the renderer draws the rest
        drawn = ground and not paint
        c.resetBasePositionAndOrientation(self.ground, (0, 0, 0 if drawn else -1e3), (0, 0, 0, 1))
        for body, pos in self.distractors:
            c.resetBasePositionAndOrientation(body, pos if distractors else (0, 0, -20.0),
                                              (0, 0, 0, 1))
        if ball_xy is None:
            c.resetBasePositionAndOrientation(self.ball, (0, 0, -10.0), (0, 0, 0, 1))
        else:
            centre = np.array([ball_xy[0], ball_xy[1], cfg.ball_radius_m], float)
            to_cam = np.asarray(cam.eye) - centre
            orn = _look_rotation(to_cam / np.linalg.norm(to_cam), rotation_deg) \
                if orientation_xyzw is None else list(orientation_xyzw)
            c.resetBasePositionAndOrientation(self.ball, centre.tolist(), orn)
        if light is None:
            light = ((np.asarray(cam.eye) + np.array([0.0, 0.0, 2.0])).tolist(), 0.7, 0.35, 0.0)
        _, _, rgba, depth, seg = c.getCameraImage(
            w, h, viewMatrix=view.T.ravel().tolist(), projectionMatrix=proj.T.ravel().tolist(),
            renderer=pybullet.ER_TINY_RENDERER, lightDirection=list(light[0]), shadow=0,
            lightAmbientCoeff=light[1], lightDiffuseCoeff=light[2],
            lightSpecularCoeff=light[3])
        rgb = np.asarray(rgba, np.uint8).reshape(h, w, 4)[..., :3].copy()
        seg = np.array(seg, np.int32).reshape(h, w)
        depth = np.array(depth, np.float32).reshape(h, w)
        if paint:
            painted_ground.underlay(self.painted, light, view, proj, rgb, depth, seg, self.ground)
        return RenderedScene(rgb=rgb, depth=depth, segmentation=seg, ball_mask=(seg == self.ball),
                             view=view, projection=proj, camera=cam,
                             ball_xy=None if ball_xy is None else (float(ball_xy[0]),
                                                                   float(ball_xy[1])),
                             rotation_deg=float(rotation_deg))


def render_reference(cfg: VisionConfig, renderer: SceneRenderer | None = None) -> np.ndarray:
    """A frontal close-up of the ball as BGRA (alpha marks the ball), cropped to the ball."""
    own = renderer is None
    renderer = renderer or SceneRenderer(cfg, default_camera(cfg))
    try:
        r, side = cfg.ball_radius_m, cfg.reference_px
        dist = 8.0 * r  # far enough that perspective barely differs from the scene's
        fov = math.degrees(2.0 * math.asin(r / dist)) * 1.05
        ball_xy = (0.0, 0.0)
        eye = (0.0, -dist, r)
        shot = renderer.render(ball_xy, 0.0, eye=eye, target=(0.0, 0.0, r), up=(0.0, 0.0, 1.0),
                               width=side, height=side, fov_deg=fov, ground=False)
    finally:
        if own:
            renderer.close()
    vs, us = np.nonzero(shot.ball_mask)
    crop = (slice(vs.min(), vs.max() + 1), slice(us.min(), us.max() + 1))
    bgr, alpha = shot.bgr[crop], shot.ball_mask[crop].astype(np.uint8) * 255
    return np.dstack([bgr, alpha])


def render_ball_sprite(renderer: SceneRenderer, side_px: int, orientation_xyzw,
                       light) -> np.ndarray:
    """The 3-D ball (mesh and texture) in any orientation under a directional light, as a
    BGRA image cropped to the ball (alpha = ball), for compositing into photographs; light
    as for ``SceneRenderer.render``."""
    r = renderer.cfg.ball_radius_m
    dist = 12.0 * r
    fov = math.degrees(2.0 * math.asin(r / dist)) * 1.08
    shot = renderer.render((0.0, 0.0), eye=(0.0, -dist, r), target=(0.0, 0.0, r),
                           up=(0.0, 0.0, 1.0), width=side_px, height=side_px, fov_deg=fov,
                           ground=False, orientation_xyzw=list(orientation_xyzw), light=light)
    vs, us = np.nonzero(shot.ball_mask)
    crop = (slice(vs.min(), vs.max() + 1), slice(us.min(), us.max() + 1))
    return np.dstack([shot.bgr[crop], shot.ball_mask[crop].astype(np.uint8) * 255])
