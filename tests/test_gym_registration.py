"""Gymnasium users build the joint environments by id, for every joint and backend."""

import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

import biped_cli.envs  # noqa: F401  (registers the ids)
from biped_cli.envs import BACKENDS, JointEnv, env_id
from biped_cli.envs.registration import THESIS_JOINTS


def made(env_name: str, **kwargs):
    env = gymnasium.make(env_name, **kwargs)
    assert env.spec is not None and env.spec.id == env_name
    return env


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("joint", THESIS_JOINTS)
def test_make_every_joint_and_backend_passes_check_env(joint, backend):
    for env in (made(env_id(), joint=joint, backend=backend), made(env_id(joint), backend=backend)):
        try:
            base = env.unwrapped
            assert base.n_states == 21 and env.action_space.n == 2
            check_env(base, skip_render_check=True)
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
    env = gymnasium.make(f"biped_cli.envs:{env_id('knee')}")
    assert isinstance(env.unwrapped, JointEnv) and env.spec.kwargs["joint"] == "knee"
