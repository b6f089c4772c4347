"""Walking: the thesis gait (``gait``), how the learned tables become strides
(``trajectory``, ``curves``), the walking controller (``controller``: stages, Table 5.1's balance
terms, landing timing, the stop), its senses (``sensing``: foot contacts, odometry; ``eyes``:
re-localizing the ball from the live camera; ``kinematics``), the fall test (``falls``), one
walk from standing to standing still (``walking``), the kick after a reached stop (``kick``),
and a walk's records and comparison figures (``records``, ``metrics``). May import
``learning``, ``envs``, ``sim``, ``vision``, ``config`` and the foundation modules.
"""
