"""Outputs rendered from records: the thesis's three workbooks (``workbooks``), the per-run plots
(``plots``, ``physics_plot``), the gait plot (``gait_plot``) and PNGs encoded on worker
threads (``pngs``). May import ``learning`` records, ``locomotion`` data and everything below
them; never experiments or above.
"""
