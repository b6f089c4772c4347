"""``biped report``: figures, tables and the comparison with the thesis, built from saved run
folders only (``build``, ``data``, ``compare``, ``tables``, ``figures``, ``forgetting``,
``physics``, ``walk`` and the walk record's schema ``walk_record``, ``doc``, ``fmt``). May
import ``outputs``, ``experiments.forgetting``/``runfolder``, ``learning.records`` and
``config``; never the runner, the envs or the simulator (a test checks it).
"""
