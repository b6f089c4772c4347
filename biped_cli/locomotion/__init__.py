"""Walking: the thesis gait (``gait``) and the walking layer that turns learned tables into
strides on the simulated robot. May import ``learning``, ``envs``, ``sim``, ``vision``,
``config`` and the foundation modules.
"""
