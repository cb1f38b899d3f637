"""The HER baselines: SB3's own DQN / DDPG with ``HerReplayBuffer`` and the paper's settings (appendix A),
and two extra columns beside the paper's, with the settings a user of the SB3 ecosystem would pick: SB3's
DQN + HER with rl-zoo3's tuned DQN settings, and sb3-contrib's TQC + HER with rl-zoo3's Fetch settings (its
FetchReach-v1 entry or its FetchPush-v1 one).

These helpers only fix the settings; pass the env with the paper's reward (``reward_type="l2"``,
r = -||s - g||) and override anything by keyword. Each builds SB3's class with its inputs checked
(``checked_models``: ``predict`` refuses NaN goals, ``learn`` a budget that is not an integer >= 1), from a copy
of the arguments it is given.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np
import torch as th
from sb3_contrib import TQC
from stable_baselines3 import DDPG, DQN, HerReplayBuffer
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.type_aliases import GymEnv

from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH
from sb3_gcslnf.her.checked_models import DDPG as CheckedDDPG
from sb3_gcslnf.her.checked_models import DQN as CheckedDQN
from sb3_gcslnf.her.checked_models import TQC as CheckedTQC
from sb3_gcslnf.her.checked_models import build_her_model
from sb3_gcslnf.her.learned_reward import DEFAULT_REWARD_FORM, LearnedRewardHerReplayBuffer
from sb3_gcslnf.her.learned_reward_models import LearnedRewardDDPG, LearnedRewardDQN

HER_KWARGS = dict(n_sampled_goal=4, goal_selection_strategy="future")


def her_dqn_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """HER DQN of the paper: epsilon 0.001, gamma 0.99, target net copied after every trajectory.

    :param episode_length: T, the target net copy interval; learning starts after 2 episodes.
    """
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


def her_ddpg_kwargs(
    action_dim: int, episode_length: int = 50, noise_std: float = 0.1, random_episodes: int = 20
) -> dict[str, Any]:
    """HER DDPG of the paper: Gaussian exploration noise (DDPG's source of exploration), gamma 0.99.

    The paper's appendix B gives its network for GCSL-NF only; HER DDPG takes the original HER's actor and
    critic (3 x 256, ReLU), which keeps its tanh off the bounds on Fetch Reach where GCSL-NF's [400, 300] SiLU
    saturates (the docs' algorithms page).

    :param action_dim: the size of the Box action space (of the noise).
    :param episode_length: T.
    :param noise_std: the noise's standard deviation, in SB3's scaled actions [-1, 1].
    :param random_episodes: episodes of uniform random actions before the first update (the paper names none).
    """
    return dict(
        learning_rate=1e-3,
        batch_size=256,
        gamma=0.99,
        learning_starts=random_episodes * episode_length,
        train_freq=1,
        gradient_steps=1,
        action_noise=NormalActionNoise(np.zeros(action_dim), noise_std * np.ones(action_dim)),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=[256, 256, 256]),  # SB3's ReLU
    )


def her_dqn_tuned_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """SB3's DQN + HER with rl-zoo3's tuned DQN settings: an extra column, not the paper's.

    rl-zoo3 has no HER DQN entry for goal envs; every number is its tuned ``LunarLander-v3`` entry of
    ``rl_zoo3/hyperparams/dqn.yml`` (the same numbers as its tuned ``Acrobot-v1``): LunarLander is its
    closest small-control task, reaching a target (the pad) under a dense distance-shaped reward, as our
    -||s - g|| is. learning_rate 6.3e-4, batch_size 128, buffer_size 50000, gamma 0.99,
    target_update_interval 250, train_freq 4, gradient_steps -1 (as many as env steps), exploration
    1.0 -> 0.1 over the first 12% of training (``exploration_fraction=0.12, exploration_final_eps=0.1``,
    SB3's initial 1.0) and ``net_arch=[256, 256]`` (SB3's ReLU). Only ``learning_starts`` differs: rl-zoo3's
    0 becomes 2 episodes, since HER samples finished episodes only. HER relabels as the paper's HER DQN
    (``n_sampled_goal=4``, ``"future"``).

    :param episode_length: T; learning starts after 2 episodes.
    """
    return dict(
        learning_rate=6.3e-4,
        batch_size=128,
        buffer_size=50_000,
        learning_starts=2 * episode_length,
        gamma=0.99,
        target_update_interval=250,
        train_freq=4,
        gradient_steps=-1,
        exploration_fraction=0.12,
        exploration_final_eps=0.1,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=[256, 256]),
    )


def her_tqc_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """sb3-contrib's TQC + HER with rl-zoo3's ``FetchPush-v1`` settings: an extra column, not the paper's.

    Every number is the ``FetchPush-v1`` entry (``&her-defaults``) of ``rl_zoo3/hyperparams/tqc.yml``, the
    one rl-zoo3 shares between its Fetch and Panda tasks: buffer_size 1e6, batch_size 2048, gamma 0.95,
    learning_rate 1e-3, tau 0.05, ``net_arch=[512, 512, 512]``, ``n_critics=2``, HER ``"future"`` with
    ``n_sampled_goal=4``; the rest is TQC's default (``ent_coef="auto"``, 25 quantiles, 2 dropped per net,
    one gradient step per env step). The entry leaves ``learning_starts`` at TQC's 100; here it is at least
    2 episodes, since HER samples finished episodes only.

    :param episode_length: T; learning starts after max(100, 2 T) steps.
    """
    return dict(
        learning_rate=1e-3,
        buffer_size=1_000_000,
        batch_size=2048,
        gamma=0.95,
        tau=0.05,
        learning_starts=max(100, 2 * episode_length),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=[512, 512, 512], n_critics=2),
    )


def her_tqc_reach_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """sb3-contrib's TQC + HER with rl-zoo3's ``FetchReach-v1`` settings: an extra column, not the paper's.

    Every number is that entry of ``rl_zoo3/hyperparams/tqc.yml``: buffer_size 1e6, batch_size 256, gamma 0.95,
    learning_rate 1e-3, learning_starts 1000, ``ent_coef="auto"``, ``net_arch=[64, 64]``, ``n_critics=1``, HER
    ``"future"`` with ``n_sampled_goal=4``; the rest is TQC's default. The entry also says ``normalize: True``
    (observations and rewards through ``VecNormalize``), which ``make_her_tqc(entry="FetchReach")`` applies.

    :param episode_length: T; learning starts after max(1000, 2 T) steps.
    """
    return dict(
        learning_rate=1e-3,
        buffer_size=1_000_000,
        batch_size=256,
        gamma=0.95,
        ent_coef="auto",
        learning_starts=max(1000, 2 * episode_length),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(HER_KWARGS),
        policy_kwargs=dict(net_arch=[64, 64], n_critics=1),
    )


class ZooEntry(NamedTuple):
    """One of rl-zoo3's entries: T -> its constructor arguments, and whether it normalises (``normalize: True``)."""

    settings: Callable[[int], dict[str, Any]]
    normalize: bool


#: rl-zoo3's TQC entries for goal envs, by the name of the env it tuned them on
TQC_ENTRIES = {"FetchPush": ZooEntry(her_tqc_kwargs, False), "FetchReach": ZooEntry(her_tqc_reach_kwargs, True)}


def with_learned_reward(settings: dict[str, Any]) -> dict[str, Any]:
    """A HER baseline's ``settings`` with p_phi's reward: SB3's relabelling kept, every reward from p_phi trained
    online (``LearnedRewardHerReplayBuffer``, p_phi at its defaults), the default reward form named in its kwargs."""
    buffer_kwargs = {**settings["replay_buffer_kwargs"], "reward_form": DEFAULT_REWARD_FORM}
    return {**settings, "replay_buffer_class": LearnedRewardHerReplayBuffer, "replay_buffer_kwargs": buffer_kwargs}


def her_dqn_learned_reward_kwargs(episode_length: int = 50) -> dict[str, Any]:
    """HER DQN of the paper (``her_dqn_kwargs``), rewarded by p_phi instead of -||s - g||."""
    return with_learned_reward(her_dqn_kwargs(episode_length))


def her_ddpg_learned_reward_kwargs(action_dim: int, episode_length: int = 50) -> dict[str, Any]:
    """HER DDPG of the paper (``her_ddpg_kwargs``), rewarded by p_phi instead of -||s - g||."""
    return with_learned_reward(her_ddpg_kwargs(action_dim, episode_length))


def make_her_dqn(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DQN:
    """SB3's DQN + ``HerReplayBuffer`` with the paper's settings; T from the env's spec unless given.

    :param env: a goal env whose reward is the paper's -||s - g|| (e.g. ``reward_type="l2"``), or its id.
    :param episode_length: T (target net copy interval, learning starts); None reads the env's spec.
    :param overrides: any DQN keyword argument, replacing the paper's.
    """
    return build_her_model(CheckedDQN, her_dqn_kwargs, env, episode_length, overrides)


def make_her_ddpg(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DDPG:
    """SB3's DDPG + ``HerReplayBuffer`` with the paper's settings; T from the env's spec unless given.

    :param env: a goal env with Box actions whose reward is -||s - g|| (``reward_type="l2"``), or its id.
    :param episode_length: T (learning starts); None reads the env's spec.
    :param overrides: any DDPG keyword argument, replacing the paper's.
    """
    env = gym.make(env) if isinstance(env, str) else env
    settings = functools.partial(her_ddpg_kwargs, gym.spaces.flatdim(env.action_space))
    return build_her_model(CheckedDDPG, settings, env, episode_length, overrides)


def make_her_dqn_tuned(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DQN:
    """SB3's DQN + ``HerReplayBuffer`` with rl-zoo3's tuned DQN settings (``her_dqn_tuned_kwargs``).

    :param env: a goal env with Discrete actions whose reward is -||s - g|| (``reward_type="l2"``), or its id.
    :param episode_length: T (learning starts); None reads the env's spec.
    :param overrides: any DQN keyword argument, replacing rl-zoo3's.
    """
    return build_her_model(CheckedDQN, her_dqn_tuned_kwargs, env, episode_length, overrides)


def make_her_tqc(env: GymEnv | str, episode_length: int | None = None, entry: str = "FetchPush", **overrides: Any) -> TQC:
    """sb3-contrib's TQC + ``HerReplayBuffer`` with one of rl-zoo3's TQC entries (``TQC_ENTRIES``).

    :param env: a goal env with Box actions whose reward is -||s - g|| (``reward_type="l2"``), or its id.
    :param episode_length: T (learning starts); None reads the env's spec.
    :param entry: ``"FetchPush"`` (``her_tqc_kwargs``) or ``"FetchReach"`` (``her_tqc_reach_kwargs``, with
        ``VecNormalize`` as that entry's ``normalize: True``).
    :param overrides: any TQC keyword argument, replacing rl-zoo3's.
    """
    if entry not in TQC_ENTRIES:
        raise ValueError(f"unknown TQC entry {entry!r}; the entries are {', '.join(TQC_ENTRIES)}")
    settings, normalize = TQC_ENTRIES[entry]
    return build_her_model(CheckedTQC, settings, env, episode_length, overrides, normalize=normalize)


def make_her_dqn_learned_reward(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DQN:
    """HER DQN with the paper's settings, rewarded by p_phi (``LearnedRewardHerReplayBuffer``): the env needs no
    reward function; p_phi is saved with the model.

    :param env: a goal env with Discrete actions, or its id.
    :param episode_length: T (target net copy interval, learning starts); None reads the env's spec.
    :param overrides: any DQN keyword argument (``replay_buffer_kwargs=dict(reward_form=...)``, ...).
    """
    return build_her_model(LearnedRewardDQN, her_dqn_learned_reward_kwargs, env, episode_length, overrides)


def make_her_ddpg_learned_reward(env: GymEnv | str, episode_length: int | None = None, **overrides: Any) -> DDPG:
    """HER DDPG with the paper's settings, rewarded by p_phi (``LearnedRewardHerReplayBuffer``).

    :param env: a goal env with Box actions, or its id.
    :param episode_length: T (learning starts); None reads the env's spec.
    :param overrides: any DDPG keyword argument, replacing the paper's.
    """
    env = gym.make(env) if isinstance(env, str) else env
    settings = functools.partial(her_ddpg_learned_reward_kwargs, gym.spaces.flatdim(env.action_space))
    return build_her_model(LearnedRewardDDPG, settings, env, episode_length, overrides)
