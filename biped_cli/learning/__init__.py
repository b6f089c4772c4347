"""The learning stage: the Q-learning agents (``agent``, one class per variant), the runner that
plays an env with an agent (``runner``), the records it fills and their columns (``records``,
``columns``), lookup tables (``lookup``) and their SQLite store (``store``; its file, born whole and
opened with a reason for every refusal: ``storefile``). May import
``envs``, ``sim``, ``vision``, ``config`` and the foundation modules; never outputs,
experiments or above.
"""
