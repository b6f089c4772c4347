"""The walking-controller interface: the typed outcome and its exit codes, and a controller
that is driven by readings alone (no world)."""

from __future__ import annotations

import dataclasses
import json

import pytest

from biped_cli.locomotion.protocol import Outcome, Targets


@pytest.mark.parametrize("outcome, code", [(Outcome.REACHED, 0), (Outcome.FELL, 20),
                                           (Outcome.BALL_LOST, 21), (Outcome.UNREACHABLE, 22),
                                           (Outcome.MISSED, 23)])
def test_each_outcome_maps_once_to_its_exit_code(outcome, code):
    assert (0 if outcome.error is None else outcome.error.exit_code) == code
    assert str(outcome) == f"{outcome}" == outcome.value and json.dumps(outcome) == f'"{outcome}"'


def test_the_thesis_controller_runs_on_readings_alone(config, tmp_path):
    """Fed readings (no world), it stands, starts walking after walk.stand_s and returns
    targets for the six pitch joints, keyed by URDF name; it asks the task at a landing."""
    from biped_cli.experiments.walk import reference
    from biped_cli.locomotion.controller import WalkController
    from biped_cli.locomotion.sensing import Readings
    from biped_cli.sim.model import JOINT_NAMES, PITCH_JOINTS
    from biped_cli.sim.walkworld import FootLoads, LegGeometry

    gait = dataclasses.replace(config, walk=dataclasses.replace(config.walk, trajectory="gait"))
    ref, slip, _ = reference(gait, tmp_path / "s.sqlite")  # the gait: no tables to learn
    geo = LegGeometry(0.38, 0.38, 0.15, 0.09, 0.1)
    asked = []
    ctl = WalkController(ref, config.walk, geo, 1 / 240, slip, lambda p: asked.append(p) or True)
    ctl.aim(1.0)
    loads = FootLoads({"left": 200.0, "right": 200.0}, {"left": 0.0, "right": 0.0},
                      {"left": [-0.09, 0.15], "right": [-0.09, 0.15]}, None)
    q = dict.fromkeys(JOINT_NAMES, 0.0)
    stages = set()
    for k in range(int((config.walk.stand_s + 3 * ref.period_s) * 240)):
        t = ctl.command(Readings(k / 240, q, 0.0, 0.0, loads))
        stages.add(ctl.stage)
        assert isinstance(t, Targets)
        assert set(t.angles_rad) == {f"{s}_{j}" for s in ("left", "right") for j in PITCH_JOINTS}
    assert {"stand", "walk"} <= stages
    assert asked and asked[0].steps == 1 and asked[0].aim_toe_x_m == 1.0  # the task decides
    assert "stop" in stages  # it stopped when the task said so
