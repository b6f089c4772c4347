"""The free walker's parts, checked by hand and against PyBullet: leg IK, the body model, the
preview controller, the footstep planner and its ZMP reference, the biped12 model."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from biped_cli.config.freewalk import FreeWalkConfig
from biped_cli.config.physics import PhysicsConfig
from biped_cli.locomotion import footsteps as fs
from biped_cli.locomotion.bodymodel import BodyModel
from biped_cli.locomotion.legik import from_urdf, leg_fk, leg_ik, rot_z, to_urdf
from biped_cli.locomotion.lipm import PreviewAxis, dcm, omega, preview_gains
from biped_cli.sim.freeworld import FreeWorld
from biped_cli.sim.model import resolve_urdf
from biped_cli.sim.walkworld import Motors

SIDES = ("left", "right")


@pytest.fixture(scope="module")
def world():
    w = FreeWorld(PhysicsConfig(), Motors(0.6, 1.0, 10.0), "biped12", 0.03)
    yield w
    w.close()


def _random_pose(world, rng):
    q = {}
    for side in SIDES:
        a = (*rng.uniform(-0.3, 0.3, 3), rng.uniform(0.1, 1.2), *rng.uniform(-0.3, 0.3, 2))
        q.update(to_urdf(side, a))
    for n, v in q.items():
        world._p.resetJointState(world._robot, world._joint[n], v)
    return q


def test_leg_ik_inverts_pybullet_forward_kinematics(world):
    """Random leg poses: FK of the angles lands on PyBullet's ankle, and IK of PyBullet's
    ankle pose gives the angles back."""
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = _random_pose(world, rng)
        pos, rot, _, _ = world.base_state()
        feet = world.feet()
        for side in SIDES:
            hip = pos + rot @ world.mass_layout().hip_offset_m[side]
            angles = from_urdf(side, q)
            ankle, foot_r = leg_fk(hip, rot, angles, 0.38, 0.38)
            assert np.allclose(ankle, feet[side].ankle_m, atol=1e-5)
            assert np.allclose(foot_r, feet[side].rotation, atol=1e-5)
            back = leg_ik(hip, rot, feet[side].ankle_m, feet[side].rotation, 0.38, 0.38)
            assert np.allclose(back, angles, atol=1e-5)


def test_leg_ik_out_of_reach_is_a_straight_leg():
    angles = leg_ik(np.array([0.0, 0.0, 1.0]), np.eye(3), np.zeros(3), np.eye(3), 0.38, 0.38)
    assert angles[3] == pytest.approx(0.0, abs=1e-2)  # knee straight
    assert all(abs(a) < 1e-2 for a in angles)


def test_body_model_com_is_pybullets(world):
    rng = np.random.default_rng(1)
    body = BodyModel(world.mass_layout(), 0.38, 0.38)
    for _ in range(5):
        q = _random_pose(world, rng)
        pos, rot, _, _ = world.base_state()
        model = pos + rot @ body.com({s: from_urdf(s, q) for s in SIDES})
        assert np.allclose(model, world.com()[0], atol=1e-6)


def test_preview_controller_tracks_a_zmp_step():
    """A 0.1 m step of the ZMP reference at 1 s: tracked within 1 mm from 0.5 s after it,
    the CoM settles on it, and the pattern starts moving before the step (it previews)."""
    dt = 1 / 240
    g = preview_gains(dt, 0.75, 1.6)
    ax = PreviewAxis(g, 0.0)
    t = np.arange(0, 4, dt)
    ref = np.concatenate([np.where(t > 1.0, 0.1, 0.0), np.full(len(g.gd) + 1, 0.1)])
    zmp, com = [], []
    for k in range(len(t)):
        zmp.append(ax.step(ref[k:k + len(g.gd) + 1]))
        com.append(ax.position)
    zmp, com = np.array(zmp), np.array(com)
    assert np.abs(zmp[t > 1.5] - 0.1).max() < 1e-3
    assert com[-1] == pytest.approx(0.1, abs=1e-4)
    assert com[int(0.95 / dt)] > 0.01  # moving before the step arrives


def test_dcm_by_hand():
    w = omega(0.81)
    assert w == pytest.approx(math.sqrt(9.81 / 0.81))
    assert dcm(np.array([0.1, 0.0]), np.array([0.3, -0.2]), w) == pytest.approx(
        [0.1 + 0.3 / w, -0.2 / w])


LIM = fs.StepLimits(0.18, 0.05, 0.05, math.radians(12), 0.22)


@pytest.mark.parametrize("target", [(2.0, 0.0, 0.0), (1.5, 1.5, math.pi / 2),
                                    (0.0, 0.0, math.pi), (1.0, -0.8, -0.6)])
def test_plan_reaches_the_target_within_the_step_limits(target):
    stance = fs.Footstep("right", 0.0, -0.11, 0.0)
    steps = fs.plan(stance, target, LIM, 200)
    prev = stance
    for step in steps:
        assert step.side != prev.side
        turn = abs(fs.wrap(step.yaw - prev.yaw))
        assert turn <= LIM.max_turn_rad + 1e-9
        prev = step
    a, b = steps[-2:]
    mid = 0.5 * (a.xy + b.xy)
    assert np.hypot(*(mid - target[:2])) < 0.03
    assert abs(fs.wrap(b.yaw - target[2])) < 0.06 and abs(fs.wrap(a.yaw - b.yaw)) < 1e-9
    # at the target with the feet side by side there is nothing left to do
    assert fs.plan(b, target, LIM, 10, other=a) == []


def test_keep_apart_never_crosses_the_stance_foot():
    stance = fs.Footstep("right", 0.0, -0.11, 0.0)
    crossed = fs.keep_apart(stance, fs.Footstep("left", 0.2, -0.3, 0.0), 0.15)
    assert crossed.y == pytest.approx(-0.11 + 0.15) and crossed.x == pytest.approx(0.2)
    wide = fs.Footstep("left", 0.2, 0.2, 0.0)
    assert fs.keep_apart(stance, wide, 0.15) == wide


def test_zmp_reference_shifts_then_sits_under_each_support():
    timing = fs.StepTiming(0.1, 0.4)
    dt = 0.01
    supports = [fs.Footstep("right", 0.0, -0.11, 0.0), fs.Footstep("left", 0.2, 0.11, 0.0)]
    ref = fs.zmp_reference(np.zeros(2), supports, timing, dt, 2.0, 0.02, np.array([0.2, 0.0]))
    assert ref[5] == pytest.approx([0.01, -0.055])  # halfway through the first shift
    assert ref[30] == pytest.approx([0.02, -0.11])  # single support on the right foot
    assert ref[80] == pytest.approx([0.22, 0.11])  # then on the left one
    assert ref[-1] == pytest.approx([0.2, 0.0])  # and at the end between the feet


def test_swing_lifts_and_lands_flat():
    a, b = fs.Footstep("left", 0.0, 0.11, 0.0), fs.Footstep("left", 0.3, 0.11, 0.2)
    start, _ = fs.swing_pose(a, b, 0.0, 0.05)
    top, _ = fs.swing_pose(a, b, 0.5, 0.05)
    end, yaw = fs.swing_pose(a, b, 1.0, 0.05)
    assert start == pytest.approx([0.0, 0.11, 0.0]) and end == pytest.approx([0.3, 0.11, 0.0])
    assert top[2] == pytest.approx(0.05) and yaw == pytest.approx(0.2)


def test_biped12_is_labelled_and_has_ankle_roll():
    path = resolve_urdf(None, "biped12")
    root = ET.parse(path).getroot()
    joints = {j.get("name"): j for j in root.iter("joint") if j.get("type") == "revolute"}
    assert len(joints) == 12
    for side in SIDES:
        lim = joints[f"{side}_ankle_roll"].find("limit")
        assert math.degrees(float(lim.get("lower"))) == pytest.approx(-30)
        lim = joints[f"{side}_hip_roll"].find("limit")
        assert math.degrees(float(lim.get("lower"))) == pytest.approx(-45)
    assert "GOES BEYOND" in path.read_text() and "no ankle roll" in path.read_text()


def test_biped12_stands_free_for_ten_seconds():
    w = FreeWorld(PhysicsConfig(), Motors(0.6, 1.0, 10.0), "biped12", 0.03)
    try:
        w.drive({n: 0.0 for n in w.joint_names})
        start = w.base_state()[0]
        w.step(2400)
        pos, rot, _, _ = w.base_state()
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, rot[2, 2]))))
        # measured: 0.05 deg and 5.3 mm (a slow sideways creep on the box soles)
        assert tilt < 0.5 and np.hypot(*(pos - start)[:2]) < 0.01
    finally:
        w.close()


def test_free_walk_settings_are_ranged():
    problems = FreeWalkConfig(max_turn_deg=90.0, hip_height_m=0.9).validate()
    assert any("free.max_turn_deg" in p for p in problems)
    assert any("free.hip_height_m" in p for p in problems)
    assert FreeWalkConfig().validate() == []


def test_foot_headings_follow_rot_z():
    assert rot_z(math.pi / 2) @ np.array([1.0, 0.0, 0.0]) == pytest.approx([0.0, 1.0, 0.0])


@pytest.mark.parametrize("robot", ["thesis10", "biped12"])
def test_the_generator_writes_both_shipped_copies(robot):
    """urdf/tools/make_urdf.py builds each robot; the repository and package copies equal it."""
    import importlib.util
    from pathlib import Path

    from biped_cli.sim.model import ROBOTS

    root = Path(__file__).resolve().parent.parent
    spec = importlib.util.spec_from_file_location("make_urdf", root / "urdf/tools/make_urdf.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)  # the module writes nothing unless run as a script
    text = gen.build(robot)
    assert (root / "urdf" / ROBOTS[robot]).read_text() == text
    assert resolve_urdf(None, robot).read_text() == text


def test_a_closed_plan_rests_between_the_feet_as_the_next_plan_will():
    stance = fs.Footstep("left", 0.0, 0.11, 0.0)
    target = (0.02, 0.0, 0.0)  # within the tolerance: one step beside the stance foot
    steps = fs.plan(stance, target, LIM, 8)
    assert [s.side for s in steps] == ["right"]  # no closing step of the stance foot
    sup, end = fs.ends([stance] + steps, LIM.width_m, 0.02)
    assert sup == [stance]  # the closing foot gets no single support of its own
    assert end == pytest.approx([0.01 + 0.02, 0.0])  # midway, 0.02 m ahead
    # at that touchdown the next plan is empty: the ZMP goes between the feet, as planned
    assert fs.plan(steps[0], target, LIM, 8, other=stance) == []
    far = fs.plan(stance, (2.0, 0.0, 0.0), LIM, 4)
    assert fs.ends([stance] + far, LIM.width_m, 0.02)[0] == [stance] + far


def test_rotation_of_is_rodrigues():
    from scipy.spatial.transform import Rotation

    from biped_cli.locomotion.freesense import rotation_of

    v = np.array([0.3, -0.2, 0.5])
    assert rotation_of(v) == pytest.approx(Rotation.from_rotvec(v).as_matrix(), abs=1e-12)
    assert rotation_of(np.zeros(3)) == pytest.approx(np.eye(3))


def test_the_attitude_filter_smooths_the_imus_noise_and_keeps_its_level():
    from biped_cli.locomotion.freesense import Estimator, Reading

    rng = np.random.default_rng(0)
    dt, sigma, level = 1 / 240, math.radians(0.2), math.radians(1.0)
    spread = {}
    for tau in (0.0, 0.1):
        est = Estimator(None, {}, 0.0, dt, 3.5)
        est.attitude_tau_s = tau
        rolls = []
        for k in range(2400):
            r = Reading(k * dt, {}, {}, level + rng.normal(0, sigma), rng.normal(0, sigma),
                        rng.normal(0, math.radians(0.5), 3), {}, {})
            est._attitude(r)
            rolls.append(est.roll)
        rolls = np.array(rolls[1200:])
        spread[tau] = float(rolls.std())
        assert rolls.mean() == pytest.approx(level, abs=math.radians(0.05))
    assert spread[0.0] == pytest.approx(sigma, rel=0.1)
    assert spread[0.1] < spread[0.0] / 4


def test_a_plan_closes_where_the_touchdown_plan_will_find_the_feet_closed():
    # in a turn, the right foot 3 cm behind and 10 deg off: beside the left foot when asked
    # from the right foot (as the planner and the touchdown's plan ask), not the other way
    left = fs.Footstep("left", 0.0, 0.0, math.radians(-12))
    right = fs.Footstep("right", -0.03, -0.245, math.radians(-10))
    assert fs.closes(right, left, LIM.width_m) and not fs.closes(left, right, LIM.width_m)
    at_touchdown = fs.plan(right, fs.frame_of(right, LIM.width_m), LIM, 8, other=left)
    supports, end = fs.ends([left, right], LIM.width_m, 0.02)
    assert at_touchdown == [] and supports == [left]  # both: nothing swings after the right
    assert end == pytest.approx(fs.stand_point(left, right, 0.02))
