"""Joint environments: one Gymnasium interface (``base``), two backends — the thesis's grid
replica (``grid``) and the PyBullet biped balanced on one leg (``physics``), the picture
``render()`` draws of a grid state (``picture``), registered with
Gymnasium on import (``registration``: ``gymnasium.make("biped/Hip-v0", backend="grid")``). May
import ``sim``, ``vision``, ``config`` and the foundation modules; never ``learning`` or above.
"""

from __future__ import annotations

from pathlib import Path

from biped_cli.config import resolve
from biped_cli.envs.base import JointEnv, Move
from biped_cli.envs.grid import GridJointEnv, grid_deg
from biped_cli.envs.registration import env_id, register_envs
from biped_cli.errors import ConfigError

BACKENDS = ("grid", "pybullet")

__all__ = [
    "BACKENDS",
    "GridJointEnv",
    "JointEnv",
    "Move",
    "env_id",
    "grid_deg",
    "make_env",
    "make_joint_env",
]


def make_env(
    config, joint: str, fixed_deg: dict[str, float] | None = None, leg: str | None = None
) -> JointEnv:
    """Build the environment of ``joint`` on ``leg`` (default: the run's) for the backend."""
    j = config.joints[joint]
    if config.run.backend == "grid":
        return GridJointEnv(
            grid_deg(j.start_deg, j.goal_deg, j.states),
            config.task.actions,
            config.task.stay_limit,
            config.reward_rate,
        )
    from biped_cli.envs.physics import PyBulletJointEnv  # imports pybullet only when asked

    return PyBulletJointEnv(config, joint, fixed_deg=fixed_deg, leg=leg)


def make_joint_env(
    joint: str = "hip",
    backend: str | None = None,
    config: str | Path | None = None,
    seed: int | None = None,
    leg: str | None = None,
    render_mode: str | None = None,
) -> JointEnv:
    """The Gymnasium entry point: ``joint``'s env from the thesis config (``config``: YAML).

    ``backend`` is required: ``"pybullet"`` (the physics biped, the CLI's default) or
    ``"grid"`` (the thesis's MATLAB replica), so a script never gets one while meaning the
    other. ``render_mode="rgb_array"``: ``render()`` returns an RGB image of the state.
    """
    if backend not in BACKENDS:
        raise ConfigError(
            f"biped's joint environments need backend='pybullet' (the physics biped, the CLI's "
            f"default) or backend='grid' (the thesis's MATLAB replica), got {backend!r}: e.g. "
            f"gymnasium.make({env_id(joint)!r}, backend='pybullet')"
        )
    if render_mode not in (None, *JointEnv.metadata["render_modes"]):
        raise ConfigError(f"render_mode must be one of {JointEnv.metadata['render_modes']} or "
                          f"None, got {render_mode!r}")
    run = {"backend": backend, "seed": seed, "leg": leg}
    env = make_env(resolve(None if config is None else Path(config), {"run": run}), joint)
    env.render_mode = render_mode
    return env


make_joint_env.metadata = JointEnv.metadata  # gymnasium.make checks render_mode against it


register_envs()
