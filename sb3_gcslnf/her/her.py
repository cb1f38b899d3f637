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
from stable_baselines3.common.vec_env import VecEnv

from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH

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


def _episode_length(env: gym.Env | VecEnv, episode_length: int | None) -> int:
    """``episode_length`` if given, else the env's ``spec.max_episode_steps``."""
    if episode_length is not None:
        return episode_length
    spec = env.get_attr("spec", indices=[0])[0] if isinstance(env, VecEnv) else env.spec
    if spec is None or spec.max_episode_steps is None:
        raise ValueError("the HER baselines need the episode length: pass episode_length or an env with a TimeLimit spec")
    return int(spec.max_episode_steps)


def make_her_dqn(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DQN:
    """SB3's DQN + ``HerReplayBuffer`` with the paper's settings; T from the env's spec unless given.

    :param env: a goal env whose reward is the paper's -||s - g|| (e.g. ``reward_type="l2"``), or its id.
    :param episode_length: T (target net copy interval, learning starts); None reads the env's spec.
    :param overrides: any DQN keyword argument, replacing the paper's.
    """
    env = gym.make(env) if isinstance(env, str) else env
    return DQN("MultiInputPolicy", env, **{**her_dqn_kwargs(_episode_length(env, episode_length)), **overrides})


def make_her_ddpg(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DDPG:
    """SB3's DDPG + ``HerReplayBuffer`` with the paper's settings; T from the env's spec unless given.

    :param env: a goal env with Box actions whose reward is -||s - g|| (``reward_type="l2"``), or its id.
    :param episode_length: T (learning starts); None reads the env's spec.
    :param overrides: any DDPG keyword argument, replacing the paper's.
    """
    env = gym.make(env) if isinstance(env, str) else env
    action_dim = int(np.prod(env.action_space.shape))
    kwargs = her_ddpg_kwargs(action_dim, _episode_length(env, episode_length))
    return DDPG("MultiInputPolicy", env, **{**kwargs, **overrides})
