"""``biped report``: figures, tables and the comparison with the thesis, built from saved run
folders only (``build``, ``data``, ``compare``, ``tables``, ``figures``, ``forgetting``,
``physics``, ``doc``, ``fmt``). May import ``outputs``,
``experiments.forgetting``/``runfolder`` and ``learning.records``; never the runner, the envs
or the simulator (a test checks it).
"""
