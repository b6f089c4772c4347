"""The columns of a run's records and the files they are saved in.

Every output (workbooks, plots, the report) reads records by these names, so an output never
depends on an environment module.
"""

STEP_COLUMNS = (
    "episode", "random", "action_index", "explored", "forced", "state", "next_state", "reward",
    "counted", "epsilon", "dt_s", "goal",
)  # fmt: skip
TIMING_COLUMNS = ("dt_s", "time_s", "total_time_s")  # wall-clock, not reproducible
#: What a physics backend measures per move (``info["measure"]``): the extra Intermediate
#: workbook columns, in order.
PHYSICS_COLUMNS = (
    "commanded_deg",
    "measured_deg",
    "zmp_x_m",
    "zmp_y_m",
    "margin_m",
    "stable",
    "torque_nm",
    "sim_time_s",
)
STEPS_CSV, EPISODES_CSV, QTABLES_CSV = "steps.csv", "episodes.csv", "q_tables.csv"
