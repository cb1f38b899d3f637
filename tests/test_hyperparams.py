"""The rl-zoo3 files in hyperparams/ hold the same HER DQN / DDPG settings as ``sb3_gcslnf.her``."""

from pathlib import Path

import gymnasium as gym
import pytest
import yaml
from stable_baselines3 import HerReplayBuffer
from torch import nn

from sb3_gcslnf.her import her_ddpg_kwargs, her_dqn_kwargs

HYPERPARAMS = Path(__file__).parents[1] / "hyperparams"


def zoo_settings(file: str) -> dict[str, dict]:
    """Each env's settings as rl-zoo3 reads them: strings of code evaluated, the buffer class resolved."""
    settings = yaml.safe_load((HYPERPARAMS / file).read_text())
    for entry in settings.values():
        for key in ("policy_kwargs", "replay_buffer_kwargs"):
            entry[key] = eval(entry[key], {"nn": nn})  # as rl-zoo3 does
        assert entry.pop("replay_buffer_class") == "HerReplayBuffer"
        entry["replay_buffer_class"] = HerReplayBuffer
    return settings


def horizon(env_id: str) -> int:
    return gym.spec(env_id).max_episode_steps


@pytest.mark.parametrize("file, algorithm_kwargs", [("her_dqn.yml", her_dqn_kwargs), ("her_ddpg.yml", her_ddpg_kwargs)])
def test_zoo_files_agree_with_the_helpers(file, algorithm_kwargs):
    settings = zoo_settings(file)
    assert len(settings) >= 4
    for env_id, entry in settings.items():
        assert entry["env_kwargs"]["reward_type"] in ("l2", "dense")  # -||s - g|| (dense is Fetch's name for it)
        assert entry["policy"] == "MultiInputPolicy" and entry["n_timesteps"] > 0
        if file == "her_dqn.yml":
            expected = her_dqn_kwargs(horizon(env_id))
        else:
            expected = her_ddpg_kwargs(action_dim=4, episode_length=horizon(env_id))
            noise = expected.pop("action_noise")
            assert entry["noise_type"] == "normal" and entry["noise_std"] == pytest.approx(noise._sigma[0])
        for key, value in expected.items():
            assert entry[key] == value, (env_id, key)
