"""Outputs rendered from records: the thesis's three workbooks (``workbooks``), the per-run plots
(``plots``, ``physics_plot``) and the gait plot (``gait_plot``). May import ``learning``
records, ``locomotion`` data and everything below them; never experiments or above.
"""
