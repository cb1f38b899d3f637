"""The paper's HER baselines (appendix A) are SB3's own DQN / DDPG with ``HerReplayBuffer``.

These helpers only fix the paper's settings; pass the env with the paper's reward
(``reward_type="l2"``, r = -||s - g||) and override anything by keyword.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import DDPG, DQN, HerReplayBuffer
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.type_aliases import GymEnv

from sb3_gcslnf.common.policies import DEFAULT_NET_ARCH

HER_KWARGS = dict(n_sampled_goal=4, goal_selection_strategy="future")


def her_dqn_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """HER DQN of the paper: epsilon 0.001, gamma 0.99, target net copied after every trajectory."""
    return dict(
        learning_rate=1e-3,
        batch_size=256,
        gamma=0.99,
        learning_starts=2 * episode_length,  # HER samples finished episodes only
        train_freq=1,
        gradient_steps=1,
        target_update_interval=episode_length,
        exploration_initial_eps=0.001,
        exploration_final_eps=0.001,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=list(DEFAULT_NET_ARCH), activation_fn=th.nn.SiLU),
    )


def her_ddpg_kwargs(action_dim: int, episode_length: int = 50, noise_std: float = 0.1) -> dict[str, Any]:
    """HER DDPG: Gaussian exploration noise (DDPG's source of exploration), gamma 0.99."""
    return dict(
        learning_rate=1e-3,
        batch_size=256,
        gamma=0.99,
        learning_starts=2 * episode_length,
        train_freq=1,
        gradient_steps=1,
        action_noise=NormalActionNoise(np.zeros(action_dim), noise_std * np.ones(action_dim)),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=list(DEFAULT_NET_ARCH), activation_fn=th.nn.SiLU),
    )


def make_her_dqn(env: GymEnv | str, episode_length: int = 50, **overrides: Any) -> DQN:
    return DQN("MultiInputPolicy", env, **{**her_dqn_kwargs(episode_length), **overrides})


def make_her_ddpg(env: GymEnv | str, episode_length: int = 50, **overrides: Any) -> DDPG:
    if isinstance(env, str):
        env = gym.make(env)
    action_dim = int(np.prod(env.action_space.shape))
    return DDPG("MultiInputPolicy", env, **{**her_ddpg_kwargs(action_dim, episode_length), **overrides})


__all__ = ["her_ddpg_kwargs", "her_dqn_kwargs", "make_her_ddpg", "make_her_dqn"]
