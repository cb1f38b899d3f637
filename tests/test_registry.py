"""The algorithm registry: every algorithm registered once, and each builds on the envs it supports."""

from __future__ import annotations

import gymnasium as gym
import pytest
from sb3_contrib import TQC
from stable_baselines3 import DDPG, DQN

from sb3_gcslnf import ALGORITHMS, GCSL, GCSLNF, WGCSL, ContrastiveRL, HerA2C
from sb3_gcslnf.her import LearnedRewardDDPG, LearnedRewardDQN


def test_every_algorithm_of_the_paper_and_the_extra_columns_is_registered_once():
    classes = {name: entry.model_class for name, entry in ALGORITHMS.items()}
    assert classes == {
        "gcslnf": GCSLNF, "gcsl": GCSL, "wgcsl": WGCSL, "her_a2c": HerA2C, "crl": ContrastiveRL,
        "her_dqn": DQN, "her_ddpg": DDPG, "her_dqn_tuned": DQN, "her_tqc": TQC,
        "her_dqn_learned": LearnedRewardDQN, "her_ddpg_learned": LearnedRewardDDPG,
    }  # fmt: skip
    assert all(name == entry.name for name, entry in ALGORITHMS.items())
    assert ALGORITHMS["her_dqn_tuned"].paper_name == "HER DQN (tuned)" and ALGORITHMS["her_tqc"].paper_name == "TQC + HER"


@pytest.mark.parametrize("name", ALGORITHMS)
def test_make_builds_the_registered_class_on_each_env_it_supports(name):
    entry = ALGORITHMS[name]
    for env_id in ("sb3_gcslnf/PointMass-v0", "sb3_gcslnf/CarPointMass-v0"):
        env = gym.make(env_id, **entry.env_kwargs)
        if not entry.supports(env.action_space):
            continue
        model = entry.make(env, seed=0, policy_kwargs=dict(net_arch=[8]))
        # the HER factories build SB3's classes with input checks (``her/checked_models.py``), of the same name
        assert isinstance(model, entry.model_class) and type(model).__name__ == entry.model_class.__name__
        assert model.seed == 0
