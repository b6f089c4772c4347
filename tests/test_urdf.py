"""The robot model: structure, limits that admit the learning grids, and a free-standing test."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from biped_cli.config.physics import PhysicsConfig
from biped_cli.sim.simulator import JOINT_NAMES, Simulator, resolve_urdf

URDF = resolve_urdf(PhysicsConfig().urdf)
GRIDS_DEG = {"hip_pitch": (-45.0, 45.0), "knee_pitch": (0.0, 90.0), "ankle_pitch": (-30.0, 30.0)}


@pytest.fixture(scope="module")
def robot() -> ET.Element:
    return ET.parse(URDF).getroot()


def test_ten_named_revolute_joints_and_a_camera(robot):
    revolute = [j.get("name") for j in robot.iter("joint") if j.get("type") == "revolute"]
    assert sorted(revolute) == sorted(JOINT_NAMES)
    links = {link.get("name") for link in robot.iter("link")}
    assert {"torso", "camera_link", "left_foot", "right_foot"} <= links


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("joint", sorted(GRIDS_DEG))
def test_limits_admit_the_learning_grids(robot, side, joint):
    (j,) = [j for j in robot.iter("joint") if j.get("name") == f"{side}_{joint}"]
    limit = j.find("limit")
    lo, hi = math.degrees(float(limit.get("lower"))), math.degrees(float(limit.get("upper")))
    g_lo, g_hi = GRIDS_DEG[joint]
    assert lo <= g_lo + 1e-6 and hi >= g_hi - 1e-6
    assert float(limit.get("effort")) > 0 and float(limit.get("velocity")) > 0


def test_every_link_has_mass_and_positive_inertia(robot):
    total = 0.0
    for link in robot.iter("link"):
        inertial = link.find("inertial")
        mass = float(inertial.find("mass").get("value"))
        inertia = inertial.find("inertia")
        assert mass > 0
        assert all(float(inertia.get(k)) > 0 for k in ("ixx", "iyy", "izz"))
        total += mass
    assert total == pytest.approx(41.59, abs=0.01)  # de Leva fractions of 50 kg (README)


def test_interpretations_are_stated_in_the_file():
    text = URDF.read_text()
    assert "circumference" in text and "de Leva" in text


def test_loads_without_warnings(capfd):
    capfd.readouterr()
    sim = Simulator(PhysicsConfig())
    sim.close()
    out, err = capfd.readouterr()
    noise = [
        line for line in (out + err).splitlines()
        if line.strip() and not line.startswith(("pybullet build time", "argv[0]"))
    ]
    assert noise == []


def test_stands_ten_seconds_on_a_free_base():
    """Both feet down, every joint held at the standing pose: no tilt, no drift."""
    physics = PhysicsConfig()
    with Simulator(physics) as sim:
        stand = {**physics.stand_deg.by_joint("left"), **physics.stand_deg.by_joint("right")}
        sim.place(stand, "left_foot", (0.0, 0.05))
        start, _ = sim.torso_pose()
        worst_tilt = 0.0
        for _ in range(100):
            sim.step(24)
            worst_tilt = max(worst_tilt, sim.torso_pose()[1])
        end, _ = sim.torso_pose()
        assert sim.sim_time_s == pytest.approx(10.0)
        assert worst_tilt < 2.0
        assert np.linalg.norm(np.subtract(end, start)) < 0.01
        assert {c.link for c in sim.foot_contacts()} == {"left_foot", "right_foot"}
