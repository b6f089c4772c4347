"""Config loading: defaults, layering, and one-line errors for bad files and values."""

import pytest
from conftest import ROOT

from biped_cli.config import Config, dump_yaml, resolve
from biped_cli.errors import ConfigError


def write(tmp_path, text):
    p = tmp_path / "c.yaml"
    p.write_text(text)
    return p


def test_shipped_thesis_yaml_is_the_embedded_default():
    """configs/thesis.yaml is `biped config` output: regenerate it when a default changes."""
    assert (ROOT / "configs" / "thesis.yaml").read_text() == dump_yaml(resolve())
    assert resolve(ROOT / "configs" / "thesis.yaml") == resolve()


def test_thesis_defaults():
    c = Config()
    assert (c.agent.alpha, c.agent.gamma, c.agent.epsilon, c.agent.epsilon_decay) == (
        0.99,
        0.9,
        0.5,
        0.98,
    )
    assert c.task.actions == (0, 1) and c.task.stay_limit == 3
    assert c.task.execution_start == (1, 18)
    assert {k: (j.start_deg, j.goal_deg, j.states) for k, j in c.joints.items()} == {
        "hip": (-45, 45, 21),
        "knee": (0, 90, 21),
        "ankle": (-30, 30, 21),
    }
    assert c.reward_rate == 0.99


@pytest.mark.parametrize("case", ["case1", "case2", "case3"])
def test_case_configs_load(case):
    cfg = resolve(ROOT / "configs" / f"{case}.yaml")
    assert all(j.states == 9 for j in cfg.joints.values())


def test_layering_cli_over_file_over_defaults(tmp_path):
    p = write(tmp_path, "run: {seed: 5}\nagent: {gamma: 0.8}\n")
    cfg = resolve(p, {"run": {"seed": 9, "backend": None}})
    assert cfg.run.seed == 9 and cfg.agent.gamma == 0.8 and cfg.agent.alpha == 0.99


def test_fingerprint_tracks_learning_settings_only(tmp_path):
    base = resolve()
    assert resolve(None, {"run": {"seed": 3}}).fingerprint("hip") == base.fingerprint("hip")
    assert resolve(None, {"agent": {"gamma": 0.8}}).fingerprint("hip") != base.fingerprint("hip")
    assert base.fingerprint("hip") != base.fingerprint("knee")
    # an option switched off (None) is left out of the hash, but still differs from a value
    off = resolve(write(tmp_path, "task: {stay_limit: null}\n"))
    assert off.task.stay_limit is None and off.fingerprint("hip") != base.fingerprint("hip")
    nearer = resolve(None, {"task": {"goal": 11, "execution_start": [1, 10]}})
    assert nearer.fingerprint("hip") != base.fingerprint("hip")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("agent: {alpah: 0.5}\n", "unknown key agent.alpah"),
        ("colour: red\n", "unknown key colour"),
        ("agent: {alpha: 0}\n", "agent.alpha must be in (0, 1]"),
        ("agent: {alpha: 1.5}\n", "agent.alpha must be in (0, 1]"),
        ("agent: {alpha: fast}\n", "agent.alpha must be a number"),
        ("joints: {hip: {states: 1}}\n", "joints.hip.states must be in 2..10000"),
        ("joints: {hip: {states: 2.5}}\n", "joints.hip.states must be a whole number"),
        ("task: {actions: [0]}\n", "forward step"),
        ("task: {execution_start: [0, 18]}\n", "task.execution_start"),
        ("task: {goal: 1}\n", "task.goal must be in 2..21"),
        ("task: {goal: 12}\n", "below the goal state 12"),
        ("task: {goal_shift: [101, 11]}\n", "below the goal state 11"),
        ("run: {backend: gpu}\n", "run.backend must be one of"),
        ("- just\n- a list\n", "must hold a mapping"),
        ("agent: [1, 2]\n", "agent must be a mapping"),
    ],
)
def test_bad_values_are_one_line_errors(tmp_path, text, message):
    with pytest.raises(ConfigError) as exc:
        resolve(write(tmp_path, text))
    assert message in str(exc.value)
    assert "\n" not in str(exc.value)


def test_not_yaml(tmp_path):
    with pytest.raises(ConfigError, match="not valid YAML"):
        resolve(write(tmp_path, "agent: {alpha: [\n"))


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        resolve(tmp_path / "nope.yaml")


def test_a_per_trajectory_setting_is_one_mapping_layered_key_by_key(tmp_path):
    (tmp_path / "c.yaml").write_text("walk:\n  stop_aim_m: {gait: 0.2}\n")
    cfg = resolve(tmp_path / "c.yaml", {"walk": {"trajectory": "gait", "robot": "thesis10"}})
    assert (cfg.walk.stop_aim_m.tables, cfg.walk.stop_aim_m.gait) == (0.16, 0.2)
    assert cfg.walk.aim_gap_m == 0.2
    assert "stop_aim_m: {tables: 0.16, gait: 0.2}" in dump_yaml(cfg)
    with pytest.raises(ConfigError, match=r"walk.odo_slip_m.tables must be in \[-0.1, 0.1\]"):
        resolve(None, {"walk": {"odo_slip_m": {"tables": -1}}})
