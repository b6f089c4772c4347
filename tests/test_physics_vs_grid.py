"""On physics, the learning runs as on the grid replica: every commanded state is reached.

The full claim (10 seeds x 200 strides x 3 joints, no falls, records equal to the grid's) is
measured by benchmarks/physics_bands.py and quoted in the README; CI checks one short run per
joint, with the Intermediate workbook's physics columns.
"""

import numpy as np
import pytest
from openpyxl import load_workbook

from biped_cli.config import resolve
from biped_cli.experiments.single import simulate
from biped_cli.outputs.workbooks import INTERMEDIATE_HEADERS, PHYSICS_HEADERS, write_intermediate

KEY = ["episode", "counted", "action", "state", "next_state", "reward", "epsilon"]


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_physics_learning_equals_the_grid_replica(joint, tmp_path):
    phys = resolve(None, {"run": {"backend": "pybullet", "seed": 4}})
    grid = resolve(None, {"run": {"backend": "grid", "seed": 4}})
    rec_p, table_p, _ = simulate(phys, joint, "learning", 12)
    rec_g, table_g, _ = simulate(grid, joint, "learning", 12)
    steps = rec_p.steps
    assert steps["stable"].astype(bool).all()  # no falls
    assert (steps["measured_deg"] - steps["commanded_deg"]).abs().max() < 0.5
    np.testing.assert_array_equal(steps[KEY].to_numpy(), rec_g.steps[KEY].to_numpy())
    np.testing.assert_array_equal(table_p.next_state, table_g.next_state)
    ex_p, _, _ = simulate(phys, joint, "execution", 6, table_p)
    ex_g, _, _ = simulate(grid, joint, "execution", 6, table_g)
    np.testing.assert_array_equal(ex_p.episodes["iterations"], ex_g.episodes["iterations"])
    path = tmp_path / "Intermediate.xlsx"
    write_intermediate(rec_p, path)
    header = next(load_workbook(path, read_only=True).worksheets[0].iter_rows(values_only=True))
    assert header == INTERMEDIATE_HEADERS + tuple(PHYSICS_HEADERS.values())
