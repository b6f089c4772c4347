"""Simulation: the one module that imports PyBullet and opens clients (``client``), the robot
model and the URDF's location (``model``), scene construction (``guide``), the simulator's
named queries (``simulator``), the stability criterion (``stability``) and the rendered camera
scene (``scene``, ``scene_assets``). May import ``vision`` (pure geometry), ``config`` and the
foundation modules.
"""
