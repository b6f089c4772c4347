"""Print the monocular ranging error on rendered scenes, by distance and bearing band.

    .venv/bin/python benchmarks/bench_ranging.py [--scenes 200] [--seed 5] [--walks 2]
                                                 [--pitch-sigma-deg 0] [--set FIELD=VALUE]

Scenes: the ball at 0.7-4 m ground distance from the camera and bearings -45..45 deg from the
robot's heading, half in the reference orientation (any in-plane rotation) and half in random
3-D orientations. The camera is the torso camera (the URDF's height), yawed so the ball is in
view (its bearing in the image up to 30 deg off the axis) and pitched 15-45 deg down so that
4 m can be seen at all (the URDF's 45 deg sees up to about 2.7 m).

The camera pose the ball is ranged from is the one the walk estimates: ``--walks`` real
walks (``biped_cli.experiments.walk.run_walk``, guided and free, to a ball 3 m ahead) record
at every look the estimated and the true camera pose (``Look.camera_est`` / ``camera_true``);
their differences in height, pitch, roll and yaw are replayed on the benchmark's scenes (the
odometry's x/y error is the walk's, not ranging's, and is left out). ``--pitch-sigma-deg``
adds Gaussian pitch noise on top, for an IMU worse than the simulator's.

Distance error = | |estimated| - |true| | ground distance camera -> ball, as a fraction of the
true one (what ranging measures); position error = |estimated - true| ground position of the
ball relative to the camera, as a fraction of the distance (it adds the bearing error that
the pose estimate's yaw brings). Rows: camera ranging (both cues, the default), each cue alone,
and the depth buffer (idealised) with the same estimated pose.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_vision import _override  # noqa: E402

from biped_cli.config import resolve  # noqa: E402
from biped_cli.config.vision import VisionConfig  # noqa: E402
from biped_cli.experiments.detection import load_reference  # noqa: E402
from biped_cli.sim import scene  # noqa: E402
from biped_cli.vision import features, localization, ranging  # noqa: E402

BANDS_M = ((0.7, 1.5), (1.5, 2.5), (2.5, 4.0))
BEARING_BANDS = ((-45, -15), (-15, 15), (15, 45))


def _angles(pose) -> np.ndarray:
    """(yaw, pitch, roll) in rad of a camera pose (pitch + looking down)."""
    f, u = np.asarray(pose.forward, float), np.asarray(pose.up, float)
    f, u = f / np.linalg.norm(f), u / np.linalg.norm(u)
    yaw, pitch = math.atan2(f[1], f[0]), math.asin(-f[2])
    level_up = np.array([math.sin(pitch) * math.cos(yaw), math.sin(pitch) * math.sin(yaw),
                         math.cos(pitch)])
    right = np.cross(f, level_up)
    return np.array([yaw, pitch, math.atan2(np.dot(u, right), np.dot(u, level_up))])


def _pose(eye, yaw, pitch, roll=0.0) -> scene.CameraPose:
    """A camera pose at eye looking along yaw, pitched down by pitch, rolled by roll (rad)."""
    f = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw),
                  -math.sin(pitch)])
    up = np.array([math.sin(pitch) * math.cos(yaw), math.sin(pitch) * math.sin(yaw),
                   math.cos(pitch)])
    right = np.cross(f, up)
    up = math.cos(roll) * up + math.sin(roll) * right
    return scene.CameraPose(tuple(map(float, eye)), tuple(map(float, f)), tuple(map(float, up)),
                            "bench")


def walk_pose_errors(n_walks: int) -> np.ndarray:
    """(K, 4) [dz m, dyaw, dpitch, droll rad] of estimated minus true camera pose at every
    look of n_walks real walks (the guided thesis10 walk, then the free biped12 walk,
    alternating)."""
    from biped_cli.experiments.walk import WalkRequest, run_walk
    from biped_cli.locomotion import eyes, freeeyes

    looks = []  # (estimated, true) camera poses
    guided, free = eyes.Eyes.look, freeeyes.FreeEyes.look

    def guided_look(self, *args, **kwargs):
        out = guided(self, *args, **kwargs)
        looks.append((out.camera_est, out.camera_true))
        return out

    def free_look(self, t_s, torso_pos, torso_rot, guess_xy):
        est = self.estimated_camera(torso_pos, torso_rot)  # what the look ranges from
        true = scene.CameraPose(*(tuple(map(float, v)) for v in self.world.camera_pose()),
                                "true")
        looks.append((est, true))
        return free(self, t_s, torso_pos, torso_rot, guess_xy)

    eyes.Eyes.look, freeeyes.FreeEyes.look = guided_look, free_look
    try:
        for k in range(n_walks):
            robot = "thesis10" if k % 2 == 0 else "biped12"
            cfg = resolve(None, {"walk": {"robot": robot}})
            tmp = Path(tempfile.mkdtemp())
            out = run_walk(cfg, WalkRequest((3.0, 0.0), tmp, tmp / "lookup.sqlite"))
            print(f"walk {k + 1} ({robot}, guide {cfg.walk.guide}): {out.info['outcome']}, "
                  f"{len(looks)} looks so far")
    finally:
        eyes.Eyes.look, freeeyes.FreeEyes.look = guided, free
    rows = np.array([[est.eye[2] - true.eye[2], *(_angles(est) - _angles(true))]
                     for est, true in looks]).reshape(-1, 4)
    rows[:, 1:] = (rows[:, 1:] + np.pi) % (2 * np.pi) - np.pi
    # A look while the robot falls is not a pose the walk would range from.
    falling = (np.abs(rows[:, 1:]) > np.radians(5.0)).any(axis=1) | (np.abs(rows[:, 0]) > 0.05)
    print(f"{len(rows)} looks; {falling.sum()} dropped (pose error > 5 deg or 5 cm: falling); "
          f"largest kept |error|: height {1000 * np.abs(rows[~falling, 0]).max():.1f} mm, "
          "yaw/pitch/roll " + ", ".join(f"{v:.3f}" for v in np.degrees(
              np.abs(rows[~falling, 1:]).max(axis=0))) + " deg")
    return rows[~falling]


def _scene_poses(cfg: VisionConfig, n: int, rng, eye_z: float):
    """n (ball_xy, true camera pose, orientation or None) with the ball in view."""
    out = []
    while len(out) < n:
        d, b = rng.uniform(0.7, 4.0), math.radians(rng.uniform(-45.0, 45.0))
        yaw = b + math.radians(rng.uniform(-30.0, 30.0))
        pitch = math.radians(rng.uniform(15.0, 45.0))
        eye = np.array([0.09, 0.0, eye_z])
        xy = (eye[0] + d * math.cos(b), d * math.sin(b))
        cam = _pose(eye, yaw, pitch)
        view, proj = scene.camera_matrices(cfg, cam)
        px = localization.project((*xy, cfg.ball_radius_m), view, proj, cfg.image_width,
                                  cfg.image_height)
        m = 1.2 * cfg.ball_radius_m / d * 0.5 * cfg.image_height / math.tan(
            math.radians(cfg.fov_deg / 2))  # the whole ball in view
        if px is None or not (m < px[0] < cfg.image_width - m and m < px[1] < cfg.image_height
                              - m):
            continue
        q = rng.normal(size=4)
        orn = None if len(out) % 2 == 0 else (q / np.linalg.norm(q)).tolist()
        out.append((xy, cam, orn, float(rng.uniform(0, 360))))
    return out


def _errors(cfg, det, shot, est, truth_xy, variants) -> dict:
    """Relative ground error of each ranging variant (None where it gives nothing)."""
    view, proj = scene.camera_matrices(cfg, est)
    true_rel = np.subtract(truth_xy, shot.camera.eye[:2])
    out = {}
    for name, vcfg in variants.items():
        r = ranging.range_ball(det.centre_px, det.radius_px, view, proj, cfg.image_width,
                               cfg.image_height, vcfg, shot.depth)
        if r is None:
            out[name] = None
            continue
        rel = np.subtract(r.world_xyz_m[:2], est.eye[:2])
        true_d = np.linalg.norm(true_rel)
        out[name] = (abs(float(np.linalg.norm(rel)) - true_d) / true_d,
                     float(np.linalg.norm(rel - true_rel)) / true_d)
    return out


def _row(label: str, errs: list) -> str:
    """n, then median / p95 / max of the distance error and of the position error (%)."""
    got = [e for e in errs if e is not None]
    if not got:
        return f"{label:24} {'-':>5}"
    cols = []
    for k in (0, 1):
        v = [100 * e[k] for e in got]
        cols.append(f"{statistics.median(v):7.2f} {np.percentile(v, 95):7.2f} {max(v):7.2f}")
    return f"{label:24} {len(got):5} " + "   ".join(cols)


def main() -> None:
    """Render, detect, range; print the tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--walks", type=int, default=2, help="walks whose pose estimates are "
                    "replayed (0: the true pose)")
    ap.add_argument("--pitch-sigma-deg", type=float, default=0.0)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    args = ap.parse_args()
    cfg = _override(VisionConfig(), args.set)
    rng = np.random.default_rng(args.seed)
    pose_err = walk_pose_errors(args.walks) if args.walks else np.zeros((1, 4))
    dz, dang = pose_err[:, 0], np.degrees(np.abs(pose_err[:, 1:]))
    print(f"pose estimate errors from {len(pose_err)} looks: height {1000 * dz.mean():+.1f} "
          f"+- {1000 * dz.std():.1f} mm; |yaw|, |pitch|, |roll| medians "
          + ", ".join(f"{v:.3f}" for v in np.median(dang, axis=0)) + " deg; extra pitch noise "
          f"{args.pitch_sigma_deg} deg")
    eye_z = scene.robot_camera(cfg).eye[2]
    cases = _scene_poses(cfg, args.scenes, rng, eye_z)
    ref = features.prepare_reference(load_reference(cfg), cfg)
    variants = {"camera (size+ground)": cfg,
                "camera, size cue only": replace(cfg, ranging_cues="size"),
                "camera, ground cue only": replace(cfg, ranging_cues="ground"),
                "depth buffer (ideal)": replace(cfg, ranging="depth")}
    results, missed = [], 0
    with scene.SceneRenderer(cfg, scene.default_camera(cfg)) as r:
        for xy, cam, orn, rot in cases:
            shot = r.render(xy, rot, eye=cam.eye, target=tuple(np.add(cam.eye, cam.forward)),
                            up=cam.up, orientation_xyzw=orn)
            shot = replace(shot, camera=cam)
            det = features.detect(ref, shot.bgr, cfg)
            if det is None:
                missed += 1
                continue
            e = pose_err[rng.integers(len(pose_err))]
            yaw, pitch, roll = _angles(cam) + e[1:]
            pitch += math.radians(rng.normal(0.0, args.pitch_sigma_deg)) \
                if args.pitch_sigma_deg else 0.0
            est = _pose(np.add(cam.eye, (0.0, 0.0, e[0])), yaw, pitch, roll)
            dist = float(np.hypot(*np.subtract(xy, cam.eye[:2])))
            bearing = math.degrees(math.atan2(xy[1], xy[0] - cam.eye[0]))
            results.append((dist, bearing, _errors(cfg, det, shot, est, xy, variants)))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{len(cases)} scenes (seed {args.seed}), ball found in {len(results)} "
          f"({missed} missed: not ranged); load average {load:.1f}")
    print(f"{'':30} {'distance error, % of distance':>23}   {'position error, %':>23}")
    print(f"{'ranging':24} {'n':>5} " + "   ".join([f"{'median':>7} {'p95':>7} {'max':>7}"] * 2))
    for name in variants:
        print(_row(name, [e[name] for _, _, e in results]))
    main_name = next(iter(variants))
    print(f"\n{main_name} by band")
    for lo, hi in BANDS_M:
        print(_row(f"{lo}-{hi} m", [e[main_name] for d, _, e in results if lo <= d < hi]))
    for lo, hi in BEARING_BANDS:
        print(_row(f"bearing {lo}..{hi} deg", [e[main_name] for _, b, e in results
                                               if lo <= b < hi]))


if __name__ == "__main__":
    main()
