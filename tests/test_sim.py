"""The simulator wrapper: named queries, ZMP physics, determinism and model errors."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from biped_cli.config.physics import PhysicsConfig
from biped_cli.errors import ConfigError, ModelError
from biped_cli.sim.simulator import JOINT_NAMES, Simulator, leg_joint_names, resolve_urdf
from biped_cli.sim.stability import signed_distance

PHYSICS = PhysicsConfig()


def angles_deg(sim: Simulator) -> dict[str, float]:
    """Every actuated joint's measured angle (deg), by URDF name."""
    return {n: sim.joint_angle_deg(n) for n in JOINT_NAMES}


def standing(sim: Simulator, leg_deg=(0.0, 0.0, 0.0, 0.0, 0.0)) -> dict[str, float]:
    pose = {
        **dict(zip(leg_joint_names("left"), leg_deg)),
        **dict(zip(leg_joint_names("right"), leg_deg)),
    }
    sim.place(pose, "left_foot", (0.0, 0.05))
    return pose


@pytest.mark.parametrize("leg_deg", [(0, 0, 0, 0, 0), (0, 0, 20, 40, 20), (0, 0, 10, 20, 10)])
def test_zmp_of_a_static_pose_is_the_com_projection(leg_deg):
    with Simulator(PHYSICS) as sim:
        standing(sim, leg_deg)
        sim.step(240)
        zmps = []
        for _ in range(24):
            sim.step(1)
            zmps.append(sim.support_state()[0])
        com = sim.center_of_mass()
        zmp, _, margin = sim.support_state()
        assert np.linalg.norm(np.mean(zmps, axis=0) - com[:2]) < 0.01
        assert np.linalg.norm(zmp - com[:2]) < 0.01
        assert margin > 0.01


def test_a_pose_that_tips_over_is_detected():
    """Ankles plantarflexed 25 deg with the soles flat: the body leans back past the heels."""
    with Simulator(PHYSICS) as sim:
        standing(sim, (0, 0, 0, 0, -25))
        sim.step(2)
        com = sim.center_of_mass()
        assert signed_distance(com[:2], sim.support_state()[1]) < 0  # statically unstable
        sim.step(480)
        _, tilt = sim.torso_pose()
        assert tilt > PHYSICS.torso_tilt_limit_deg or sim.support_state()[2] < PHYSICS.zmp_margin_m


def _rollout(sim: Simulator) -> list[list[float]]:
    standing(sim)
    trace = []
    for k in range(6):
        sim.set_targets({"left_hip_roll": 2.0 * k, "right_hip_roll": 2.0 * k})
        sim.step(30)
        trace.append(list(angles_deg(sim).values()) + list(sim.torso_pose()[0]))
    return trace


def test_same_commands_give_identical_angles():
    with Simulator(PHYSICS) as a, Simulator(PHYSICS) as b:
        assert _rollout(a) == _rollout(b)


def test_restore_replays_exactly():
    with Simulator(PHYSICS) as sim:
        standing(sim)
        sim.step(60)
        handle = sim.save()
        t0 = sim.sim_time_s
        sim.set_targets({"left_hip_roll": 8.0})
        sim.step(90)
        first = angles_deg(sim)
        sim.restore(handle)
        assert sim.sim_time_s == t0
        sim.set_targets({"left_hip_roll": 8.0})
        sim.step(90)
        assert angles_deg(sim) == first


def test_named_queries_are_consistent():
    with Simulator(PHYSICS) as sim:
        standing(sim)
        sim.step(120)
        assert sim.max_joint_speed() < 0.1  # settled
        cap = PHYSICS.effort_limits_n_m.ankle_pitch
        assert abs(sim.joint_torque("right_ankle_pitch")) <= cap + 1e-6
        assert sim.torso_pose()[0][2] == pytest.approx(0.96, abs=0.01)
        assert {c.link for c in sim.foot_contacts()} == {"left_foot", "right_foot"}
        assert sum(c.normal_force_n for c in sim.foot_contacts()) == pytest.approx(
            41.59 * PHYSICS.gravity_mps2, rel=0.05
        )
        assert len(sim.support_state()[1]) >= 4
        assert sim.joint_limits_deg("left_hip_pitch")[0] == pytest.approx(-45.0)


def test_camera_looks_forward_and_down_from_the_torso_front():
    with Simulator(PHYSICS) as sim:
        standing(sim)
        position, forward, up = sim.camera_pose()
        torso, _ = sim.torso_pose()
        assert position[0] > torso[0] + 0.07
        # pitched 45 deg down (urdf/README.md): sees the ground 0.5-2.5 m ahead
        assert forward[0] == pytest.approx(math.cos(math.radians(45)), abs=0.02)
        assert forward[2] == pytest.approx(-math.sin(math.radians(45)), abs=0.02)
        assert up[2] == pytest.approx(math.cos(math.radians(45)), abs=0.02)


def test_unknown_joint_is_a_model_error_naming_the_joints():
    with Simulator(PHYSICS) as sim, pytest.raises(ModelError, match="left_knee_pitch"):
        sim.joint_index("left_kneee")


def test_missing_urdf_is_a_model_error():
    with pytest.raises(ModelError, match="not found"):
        Simulator(replace(PHYSICS, urdf="urdf/nope.urdf"))


@pytest.mark.parametrize("text", ["<robot><link name='a'>", "<html/>", ""])
def test_malformed_urdf_is_a_model_error(tmp_path, text):
    bad = tmp_path / "bad.urdf"
    bad.write_text(text)
    with pytest.raises(ModelError) as info:
        Simulator(replace(PHYSICS, urdf=str(bad)))
    assert "\n" not in str(info.value)


def test_urdf_lacking_a_joint_is_a_model_error(tmp_path):
    text = resolve_urdf(PHYSICS.urdf).read_text().replace("right_knee_pitch", "right_knee")
    bad = tmp_path / "renamed.urdf"
    bad.write_text(text)
    with pytest.raises(ModelError, match="lacks joint right_knee_pitch; it has: .*right_knee"):
        Simulator(replace(PHYSICS, urdf=str(bad)))


def test_default_urdf_is_the_shipped_one_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert PHYSICS.urdf is None
    assert resolve_urdf(None).is_file()
    assert resolve_urdf(None).parent.name == "data"
    (tmp_path / "mine.urdf").write_text("<robot/>")
    assert resolve_urdf("mine.urdf") == (tmp_path / "mine.urdf").resolve()
    with pytest.raises(ModelError, match="URDF file not found: urdf/biped.urdf"):
        resolve_urdf("urdf/biped.urdf")  # a user's relative path is taken from the cwd


def test_shipped_urdf_equals_the_repository_urdf():
    repo = Path(__file__).resolve().parent.parent / "urdf" / "biped.urdf"
    assert resolve_urdf(None).read_bytes() == repo.read_bytes()


def test_invalid_physics_values_are_refused():
    problems = replace(PHYSICS, time_step_s=0.0, support_leg="both").validate()
    assert any("time_step_s must be > 0" in p for p in problems)
    assert any("support_leg" in p for p in problems)
    assert PHYSICS.validate() == []
    with pytest.raises(ConfigError, match="time_step_s"):
        Simulator(replace(PHYSICS, time_step_s=-1.0))


def test_urdf_lacking_the_camera_is_a_model_error(tmp_path):
    text = resolve_urdf(PHYSICS.urdf).read_text().replace('"camera_link"', '"eye"')
    bad = tmp_path / "blind.urdf"
    bad.write_text(text)
    with pytest.raises(ModelError, match="lacks link camera_link"):
        Simulator(replace(PHYSICS, urdf=str(bad)))


def test_other_side():
    from biped_cli.sim.model import other_side

    assert (other_side("left"), other_side("right")) == ("right", "left")
    with pytest.raises(ValueError):
        other_side("middle")
