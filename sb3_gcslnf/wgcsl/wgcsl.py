"""Weighted GCSL (paper appendix A, eq. 17-19)."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.goal_transitions import GoalTransitionBuffer, GoalTransitions
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.td_algorithm import GoalTDAlgorithm
from sb3_gcslnf.common.value_policies import taken_log_probabilities
from sb3_gcslnf.common.warmup import random_warmup_steps
from sb3_gcslnf.wgcsl.losses import wgcsl_policy_loss, wgcsl_weights
from sb3_gcslnf.wgcsl.policies import MultiInputPolicy, WGCSLPolicy


class WGCSL(GoalTDAlgorithm):
    """GCSL whose imitation loss -w_t log pi(a_t | s_t, g) (eq. 17) is weighted by
    w_t = gamma^(i-t) * clip(exp(A), 0, M) * eps(A) (eq. 18), eps(A) = 1 where A is at or above the
    batch's ``percentile`` (rising linearly from 0 to ``max_percentile`` over ``learn``), else ``low_weight``.
    A = r + gamma V_target(s', g) - V(s, g) with V learned by TD (eq. 19) and a Polyak-averaged target.

    Goals are future achieved goals of the same episode (a fraction ``relabel_fraction``; the rest keep the
    desired goal, with gamma^0); rewards come from the env's ``compute_reward`` (the env's ``reward_type``
    decides; the paper's envs default to sparse), so training needs the env (also after ``load``).
    The first ``random_episodes`` trajectories use random actions, then it acts by argmax (appendix A).

    :param policy: ``"MultiInputPolicy"`` or ``WGCSLPolicy``.
    :param env: a goal env with Discrete actions, its id, or None (only for ``load``; training needs the env).
    :param learning_rate: Adam learning rate of policy and value (1e-3, appendix B), or a schedule.
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param random_episodes: trajectories of random actions before training (200, appendix A).
    :param episode_length: T, for ``random_episodes``; None reads the env's ``spec.max_episode_steps``.
    :param batch_size: transitions per gradient step.
    :param gamma: discount of the TD target and of the weight gamma^(i-t) (0.99).
    :param clip_max: M, the upper clip of exp(A) (10).
    :param max_percentile: the final advantage percentile of the threshold (80).
    :param low_weight: eps(A) below the threshold (0.05).
    :param relabel_fraction: share of rows with a relabelled goal (1.0).
    :param tau: Polyak coefficient of the target value network per gradient step (0.05; 1: the TD
        target uses the current V, as eq. 19 is written).
    :param train_freq: collect this many steps (or ``(n, "episode")``) between updates.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param replay_buffer_class: a ``GoalTransitionBuffer`` (sub)class (the default).
    :param replay_buffer_kwargs: its keyword arguments.
    :param policy_kwargs: the policy's keyword arguments (``net_arch`` [400, 300], ``activation_fn`` SiLU, ...).
    :param stats_window_size: episodes in the rollout/ means of the logger.
    :param tensorboard_log: TensorBoard log folder (None: no TensorBoard).
    :param verbose: 0 silent, 1 info, 2 debug.
    :param seed: seed of numpy, torch, the env and the action space.
    :param device: torch device ("auto": CUDA when available).
    :param _init_setup_model: build the networks now (False only inside ``load``).
    """

    policy_aliases: ClassVar = {"MultiInputPolicy": cast(type[BasePolicy], MultiInputPolicy)}  # __new__ builds a concrete one
    policy: WGCSLPolicy

    def __init__(
        self,
        policy: str | type[WGCSLPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        random_episodes: int = 200,
        episode_length: int | None = None,
        batch_size: int = 256,
        gamma: float = 0.99,
        clip_max: float = 10.0,
        max_percentile: float = 80.0,
        low_weight: float = 0.05,
        relabel_fraction: float = 1.0,
        tau: float = 0.05,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = -1,
        replay_buffer_class: type[GoalTransitionBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ):
        check_hyperparameters(type(self).__name__, locals())
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size=buffer_size,
            learning_starts=0,
            batch_size=batch_size,
            gamma=gamma,
            train_freq=train_freq,
            gradient_steps=gradient_steps,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            tau=tau,
        )
        self.clip_max = clip_max
        self.max_percentile = max_percentile
        self.low_weight = low_weight
        self.relabel_fraction = relabel_fraction
        self.random_episodes = random_episodes
        self.episode_length = episode_length
        if _init_setup_model:  # load() restores the saved learning_starts instead
            self.learning_starts = random_warmup_steps(self.env, random_episodes, episode_length)
            self._setup_model()

    @property
    def advantage_percentile(self) -> float:
        """The threshold's percentile now: 0 at the start of ``learn``, ``max_percentile`` at its end."""
        return self.max_percentile * (1.0 - self._current_progress_remaining)

    def _actor_loss(
        self, log_pi: th.Tensor, advantages: th.Tensor, batch: GoalTransitions
    ) -> tuple[th.Tensor, dict[str, float]]:
        percentile = self.advantage_percentile
        offsets = batch.goal_offsets
        weights = wgcsl_weights(advantages, offsets, self.gamma, percentile, self.clip_max, self.low_weight)
        logs = {"advantage_percentile": percentile, "weight": weights.mean().item()}
        return wgcsl_policy_loss(taken_log_probabilities(log_pi, batch.actions), weights), logs
