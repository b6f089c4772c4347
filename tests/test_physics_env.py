"""The PyBullet joint environment: Gymnasium contract, physics-decided states, falls."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import biped_cli.config as config_mod
from biped_cli.envs.physics import PyBulletJointEnv
from biped_cli.errors import ConfigError, ModelError
from biped_cli.learning.columns import PHYSICS_COLUMNS
from biped_cli.sim.model import JOINT_NAMES

CONFIG = config_mod.resolve(None)
JOINTS = ("hip", "knee", "ankle")


def make(joint="hip", config=CONFIG, **kw) -> PyBulletJointEnv:
    return PyBulletJointEnv(config, joint, **kw)


@pytest.mark.parametrize("joint", JOINTS)
def test_check_env_passes(joint):
    env = make(joint)
    try:
        check_env(env, skip_render_check=True)
    finally:
        env.close()


@pytest.mark.parametrize(
    ("joint", "fixed", "leg"),
    [("hip", None, None), ("knee", None, None), ("ankle", None, None),
     ("knee", {"hip": 45.0}, None), ("ankle", {"hip": 45.0, "knee": 90.0}, None),
     ("hip", None, "right")],
)
def test_each_joint_sweeps_its_whole_grid_without_falling(joint, fixed, leg):
    env = make(joint, fixed_deg=fixed, leg=leg)
    try:
        s, _ = env.reset(seed=0)
        assert s == 0
        for target in range(1, env.n_states):
            s, _, done, _, info = env.step(1)
            assert info["stable"], f"fell going to index {target}: {info}"
            assert s == target
            assert abs(info["measure"]["measured_deg"] - env.grid_deg[target]) < 1.0
            assert info["measure"]["margin_m"] >= CONFIG.physics.zmp_margin_m
        assert done
    finally:
        env.close()


def _rollout(env: PyBulletJointEnv, actions) -> list:
    env.reset(seed=3)
    out = []
    for a in actions:
        s, r, done, _, info = env.step(a)
        keys = ("measured_deg", "zmp_x_m", "sim_time_s")
        out.append((s, r, done, *(info.get(k) for k in keys)))
        if done:
            env.reset()
    return out


def test_same_actions_give_identical_records():
    actions = [1, 0, 1, 1, 0, 0, 0, 1, 1, 1, 0, 1]
    a, b = make(), make()
    try:
        first = _rollout(a, actions)
        assert first == _rollout(b, actions)
        assert first == _rollout(a, actions)  # and again after a reset of the same env
    finally:
        a.close()
        b.close()


def test_reached_state_is_the_grid_index_nearest_the_measured_angle():
    env = make("knee")
    try:
        env.reset(seed=0)
        _, _, _, _, info = env.step(1)
        nearest = int(np.argmin(np.abs(env.grid_deg - info["measure"]["measured_deg"])))
        assert env.state == nearest
        assert all(k in info["measure"] for k in PHYSICS_COLUMNS)
        move = env._drive(env.state, env.state + 1)
        assert tuple(move.extras) == PHYSICS_COLUMNS  # the Intermediate-workbook order
    finally:
        env.close()


def test_reset_to_a_later_start_is_deterministic():
    env = make("ankle")
    try:
        env.reset(seed=0, options={"start": 6})
        angle = env.sim.joint_angle_deg(env.joint_name)
        assert abs(angle - env.grid_deg[6]) < 1.0
        env.step(1)
        env.reset(seed=0, options={"start": 6})
        assert env.sim.joint_angle_deg(env.joint_name) == angle
    finally:
        env.close()


def test_an_unstable_move_is_reported_and_undone():
    env = make("hip")
    try:
        env.reset(seed=0)
        env.step(1)
        before = {n: env.sim.joint_angle_deg(n) for n in JOINT_NAMES}
        env.physics = replace(env.physics, torso_tilt_limit_deg=1e-6)  # any tilt is a fall
        s, _, done, _, info = env.step(1)
        assert (s, done, info["stable"]) == (1, False, False)
        # the fall is recorded where it was detected, on the way from index 1 to 2
        assert env.grid_deg[1] - 0.5 < info["measure"]["measured_deg"] < env.grid_deg[2] + 0.5
        after = {n: env.sim.joint_angle_deg(n) for n in JOINT_NAMES}
        assert after == before  # restored to the last stable state
    finally:
        env.close()


def test_unknown_urdf_joint_is_a_model_error():
    joints = {**CONFIG.joints, "hip": replace(CONFIG.joints["hip"], urdf_joint="hip_pich")}
    with pytest.raises(ModelError, match="left_hip_pich.*left_hip_pitch"):
        make("hip", replace(CONFIG, joints=joints))


def test_unknown_fixed_joint_is_a_model_error():
    with pytest.raises(ModelError, match="left_elbow"):
        make("knee", fixed_deg={"left_elbow": 10.0})


def test_grid_outside_the_joint_limits_is_a_model_error():
    joints = {**CONFIG.joints, "knee": replace(CONFIG.joints["knee"], goal_deg=120.0)}
    with pytest.raises(ModelError, match="outside its URDF limits"):
        make("knee", replace(CONFIG, joints=joints))


def test_support_leg_cannot_be_the_learning_leg():
    cfg = replace(CONFIG, physics=replace(CONFIG.physics, support_leg="left"))
    with pytest.raises(ConfigError, match="support_leg"):
        make("hip", cfg)


@pytest.mark.parametrize(
    ("joint", "physics"),
    [("hip", {"zmp_gain_sagittal_rad_per_m": 0.0}), ("knee", {"ankle_damping_s": 0.0})],
)
def test_without_its_balance_controller_the_robot_falls_and_it_is_reported(joint, physics):
    """No ZMP compensator: the swung leg carries the CoM off the toe; no damping: rocking."""
    cfg = replace(CONFIG, physics=replace(CONFIG.physics, **physics))
    env = make(joint, cfg)
    try:
        env.reset(seed=0)
        falls = []
        for _ in range(env.n_states + 5):
            before = env.state
            s, _, done, _, info = env.step(1)
            if not info["stable"]:
                falls.append(info)
                assert s == before  # back at the last stable state
            if done:
                break
        assert falls, "expected the unbalanced robot to fall"
        assert not done
    finally:
        env.close()
