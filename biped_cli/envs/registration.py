"""The joint environments under Gymnasium ids, so ``gymnasium.make`` builds them.

Importing ``biped_cli.envs`` registers ``biped/Joint-v0`` (any joint the config names, chosen by
``joint=``) and one id per thesis joint, ``biped/Hip-v0``, ``biped/Knee-v0``, ``biped/Ankle-v0``.
``biped_cli.envs.make_joint_env`` builds them. Its keyword arguments: ``backend``, required
(``"pybullet"``, the physics biped the CLI runs by default, or ``"grid"``, the thesis's MATLAB
replica: an id never picks one silently), a YAML ``config`` layered over the thesis defaults,
the run ``seed``, the ``leg`` and ``render_mode`` (``"rgb_array"``: the robot from its side on
pybullet, a picture of the grid state on grid); everything else comes from the config, as for
a run::

    import gymnasium, biped_cli.envs
    env = gymnasium.make("biped/Joint-v0", joint="knee", backend="grid")
    env = gymnasium.make("biped/Hip-v0", backend="pybullet", render_mode="rgb_array")

``gymnasium.make("biped_cli.envs:biped/Hip-v0", backend=...)`` imports the module itself first.

``biped/Approach-v0`` (``Discrete`` step lengths and stop) and ``biped/ApproachContinuous-v0``
(``Box``: the step length) are the approach to the ball on the free walker (issue 17;
``experiments.approachenv``, named here by string: this package never imports the walker)::

    env = gymnasium.make("biped/Approach-v0", ball=(1.5, 0.3), seed=0)
"""

from __future__ import annotations

import gymnasium

NAMESPACE = "biped"
VERSION = 0
THESIS_JOINTS = ("hip", "knee", "ankle")
APPROACH_ID = f"{NAMESPACE}/Approach-v{VERSION}"
APPROACH_BOX_ID = f"{NAMESPACE}/ApproachContinuous-v{VERSION}"


def env_id(joint: str | None = None) -> str:
    """The Gymnasium id of ``joint``'s environment, or of the any-joint one for None."""
    name = "Joint" if joint is None else joint.capitalize()
    return f"{NAMESPACE}/{name}-v{VERSION}"


def register_envs() -> None:
    """Register the any-joint id and one id per thesis joint (again: a no-op)."""
    entry = "biped_cli.envs:make_joint_env"  # by name: imported only when an env is made
    ids = {env_id(): {}} | {env_id(j): {"joint": j} for j in THESIS_JOINTS}
    for name, kwargs in ids.items():
        if name not in gymnasium.registry:
            gymnasium.register(id=name, entry_point=entry, kwargs=kwargs)
    approach = "biped_cli.experiments.approachenv:ApproachEnv"  # by name, as above
    for name, kwargs in ((APPROACH_ID, {}), (APPROACH_BOX_ID, {"continuous": True})):
        if name not in gymnasium.registry:
            gymnasium.register(id=name, entry_point=approach, kwargs=kwargs)
