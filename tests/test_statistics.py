"""The thesis's bands, tested over 50 seeds with the default config (no per-seed tuning)."""

import numpy as np
import pytest

from biped_cli.envs import make_env
from biped_cli.learning.runner import Rngs, execute, learn

SEEDS = range(50)


@pytest.fixture(scope="module")
def sweeps():
    from biped_cli.config import resolve

    cfg = resolve(None, {"run": {"backend": "grid"}})
    out = {}
    for joint in ("hip", "knee", "ankle"):
        runs = []
        for seed in SEEDS:
            env = make_env(cfg, joint)
            res = learn(env, cfg, 200, Rngs.from_seed(seed, f"left/{joint}/learning"))
            ex = execute(env, cfg, res.table, 200, Rngs.from_seed(seed, f"left/{joint}/execution"))
            runs.append(
                (
                    res.records.episodes["iterations"].to_numpy(),
                    ex.episodes["iterations"].to_numpy(),
                )
            )
        out[joint] = runs
    return out


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_first_episode_median_in_40_50(sweeps, joint):
    """Table 9.13: 43 / 49 / 51 iterations in episode 1."""
    first = [learning[0] for learning, _ in sweeps[joint]]
    assert 40 <= np.median(first) <= 50


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_later_episodes_mean_in_21_26(sweeps, joint):
    """9.4.3: 21-25 iterations per episode after about 10 episodes."""
    later = [learning[10:].mean() for learning, _ in sweeps[joint]]
    assert 21 <= np.median(later) <= 26
    assert 21 <= min(later) and max(later) <= 26


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_execution_between_2_and_19(sweeps, joint):
    """9.3.3: execution takes 2-18 iterations (19 from the first start index, see README)."""
    allx = np.concatenate([execution for _, execution in sweeps[joint]])
    assert allx.min() >= 2 and allx.max() <= 19
    assert allx.min() == 2 and allx.max() == 19  # both ends of the start range are drawn
