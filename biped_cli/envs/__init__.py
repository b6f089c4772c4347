"""Joint environments: one Gymnasium interface (``base``), two backends — the thesis's grid
replica (``grid``) and the PyBullet biped balanced on one leg (``physics``). May import ``sim``,
``vision``, ``config`` and the foundation modules; never ``learning`` or above.
"""

from __future__ import annotations

from biped_cli.envs.base import JointEnv, Move
from biped_cli.envs.grid import GridJointEnv, grid_deg

BACKENDS = ("grid", "pybullet")

__all__ = ["BACKENDS", "GridJointEnv", "JointEnv", "Move", "grid_deg", "make_env"]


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
