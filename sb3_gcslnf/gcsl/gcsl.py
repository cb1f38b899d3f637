"""GCSL: goal-conditioned supervised learning (paper appendix A; continuous by regression, section 5.4.2)."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.torch_layers import minimise
from sb3_gcslnf.common.warmup import random_warmup_steps
from sb3_gcslnf.gcsl.policies import GCSLActorPolicy, GCSLPolicy, GCSLSoftmaxPolicy, MultiInputPolicy


class GCSL(GoalConditionedAlgorithm):
    """GCSL imitates its own experience with hindsight goals: every tuple (s_t, a_t, g' = achieved goal at
    t + i), i > 0, is treated as a success. Discrete actions: cross entropy of softmax(logits);
    Box actions: mean squared error of a deterministic actor pi(s, g') towards a_t.

    The first ``random_episodes`` trajectories use random actions (SB3's ``learning_starts``); after that
    it acts greedily (argmax of the logits, or the actor's action), with no exploration noise.

    :param policy: ``"MultiInputPolicy"`` or a policy class (``GCSLSoftmaxPolicy``, ``GCSLActorPolicy``).
    :param env: a goal env (Dict observation with ``observation``, ``achieved_goal``, ``desired_goal``), its
        id, or None (only for ``load``).
    :param learning_rate: Adam learning rate (1e-3, appendix B), or a schedule.
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param random_episodes: trajectories of random actions before training (200, appendix A; 0 for the
        initial-bias experiment).
    :param episode_length: T, for ``random_episodes``; None reads the env's ``spec.max_episode_steps``.
    :param batch_size: hindsight tuples per gradient step.
    :param future_discount: how a hindsight goal's offset i - t is drawn: None, uniform over {1..T-t} (GCSL's
        reading); a discount d in (0, 1), with probability proportional to d^(i-t-1) (nearer goals more often).
    :param gamma: unused (GCSL has no discount; kept for SB3's interface).
    :param train_freq: collect this many steps (or ``(n, "episode")``) between updates.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param replay_buffer_class: an ``EpisodeReplayBuffer`` (sub)class (the default).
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
    policy: GCSLPolicy

    def __init__(
        self,
        policy: str | type[GCSLSoftmaxPolicy | GCSLActorPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        random_episodes: int = 200,
        episode_length: int | None = None,
        batch_size: int = 256,
        future_discount: float | None = None,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = -1,
        replay_buffer_class: type[EpisodeReplayBuffer] | None = None,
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
        )
        self.random_episodes = random_episodes
        self.episode_length = episode_length
        self.future_discount = future_discount
        if _init_setup_model:  # load() restores the saved learning_starts instead
            self.learning_starts = random_warmup_steps(self.env, random_episodes, episode_length)
            self._setup_model()

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        hindsight = self.replay_buffer.sample_hindsight(batch_size, self._vec_normalize_env, self.future_discount)
        loss = self.policy.imitation_loss(hindsight)
        minimise(loss, self._optimizers())
        return {"loss": loss.item()}
