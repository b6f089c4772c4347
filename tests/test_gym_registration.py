"""Gymnasium users build the joint environments by id, for every joint and backend."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import biped_cli.envs  # noqa: F401  (registers the ids)
from biped_cli.envs import BACKENDS, JointEnv, env_id
from biped_cli.envs.registration import THESIS_JOINTS
from biped_cli.errors import ConfigError


def made(env_name: str, **kwargs):
    env = gymnasium.make(env_name, **kwargs)
    assert env.spec is not None and env.spec.id == env_name
    return env


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("joint", THESIS_JOINTS)
def test_make_every_joint_and_backend_passes_check_env(joint, backend):
    for env in (made(env_id(), joint=joint, backend=backend, render_mode="rgb_array"),
                made(env_id(joint), backend=backend)):
        try:
            base = env.unwrapped
            assert base.n_states == 21 and env.action_space.n == 2
            check_env(base)  # render too: every declared mode, through the spec
            obs, _ = env.reset(seed=1)
            assert obs == 0  # the joint starts at its grid's first angle
        finally:
            env.close()


def test_make_takes_a_config_file(tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text("task:\n  stay_limit: 3\n")
    env = gymnasium.make(env_id("hip"), backend="grid", config=str(path))
    assert env.unwrapped.stay_limit == 3


def test_module_prefixed_id_imports_the_package_itself():
    env = gymnasium.make(f"biped_cli.envs:{env_id('knee')}", backend="grid")
    assert isinstance(env.unwrapped, JointEnv) and env.spec.kwargs["joint"] == "knee"


@pytest.mark.parametrize("name", [env_id(), env_id("hip")])
def test_the_backend_is_never_chosen_silently(name):
    with pytest.raises(ConfigError, match="backend='pybullet' .* or backend='grid'"):
        gymnasium.make(name, joint="hip") if name == env_id() else gymnasium.make(name)
    with pytest.raises(ConfigError, match="got 'physics'"):
        gymnasium.make(name, backend="physics")


@pytest.mark.parametrize("backend", BACKENDS)
def test_rgb_array_shows_the_state_as_it_changes(backend):
    env = gymnasium.make(env_id("hip"), backend=backend, render_mode="rgb_array")
    try:
        env.reset(seed=0)
        first = env.render()
        assert first.shape == (240, 320, 3) and first.dtype == np.uint8
        assert first.std() > 10  # a picture, not a blank
        for _ in range(6):
            env.step(1)
        later = env.render()
        assert later.shape == first.shape
        assert np.abs(later.astype(int) - first).sum(axis=2).astype(bool).mean() > 0.002
    finally:
        env.close()


def test_no_render_mode_renders_nothing_and_an_unknown_one_is_refused():
    env = gymnasium.make(env_id("knee"), backend="grid")
    assert env.render_mode is None and env.unwrapped.render() is None
    with pytest.warns(UserWarning, match="not in the possible render_modes"):
        with pytest.raises(ConfigError, match="render_mode must be one of"):
            gymnasium.make(env_id("knee"), backend="grid", render_mode="ansi")
