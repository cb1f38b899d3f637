"""TQC + HER with rl-zoo3's entries: its FetchReach-v1 one normalises through VecNormalize, and the grid keeps
those statistics in its checkpoints, its kept models and every evaluation."""

from __future__ import annotations

import gymnasium as gym
import pytest
from stable_baselines3.common.vec_env import VecNormalize

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf import make_her_tqc

CAR = "sb3_gcslnf/CarPointMass-v0"


def test_make_her_tqc_takes_rl_zoo3s_fetch_reach_or_fetch_push_entry():
    reach = make_her_tqc(gym.make(CAR, reward_type="l2"), entry="FetchReach")
    normalization = reach.get_vec_normalize_env()
    assert isinstance(normalization, VecNormalize) and normalization.gamma == 0.95 and normalization.norm_reward
    assert (reach.batch_size, reach.learning_starts, reach.policy_kwargs["net_arch"], reach.critic.n_critics) == (
        256, 1000, [64, 64], 1)  # fmt: skip
    push = make_her_tqc(gym.make(CAR, reward_type="l2"))
    assert push.get_vec_normalize_env() is None and push.batch_size == 2048 and push.critic.n_critics == 2
    with pytest.raises(ValueError, match="unknown TQC entry 'FetchSlide'; the entries are FetchPush, FetchReach"):
        make_her_tqc(CAR, entry="FetchSlide")
