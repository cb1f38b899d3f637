"""GCSL: goal-conditioned supervised learning (paper appendix A; continuous by regression, section 5.4.2)."""

from __future__ import annotations

from typing import Any, ClassVar

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.policies import DiscreteGoalPolicy
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.warmup import random_warmup_steps
from sb3_gcslnf.gcsl.losses import gcsl_loss_continuous, gcsl_loss_discrete
from sb3_gcslnf.gcsl.policies import GoalActorPolicy


class GCSL(GoalConditionedAlgorithm):
    """GCSL imitates its own experience with hindsight goals: every tuple (s_t, a_t, g' = achieved goal at
    t + i), i > 0, is treated as a success. Discrete actions: cross entropy of softmax(logits);
    Box actions: mean squared error of a deterministic actor pi(s, g') towards a_t.

    The first ``random_episodes`` trajectories use random actions (SB3's ``learning_starts``); after that
    it acts greedily (argmax of the logits, or the actor's action), with no exploration noise.

    :param random_episodes: trajectories of random actions before training (200, appendix A; 0 for the
        initial-bias experiment).
    :param episode_length: T, for ``random_episodes``; None reads the env's ``spec.max_episode_steps``.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    Other parameters as in ``GCSLNF``; ``gamma`` is unused (kept for SB3's interface).
    """

    policy_classes: ClassVar = {spaces.Discrete: DiscreteGoalPolicy, spaces.Box: GoalActorPolicy}
    policy: DiscreteGoalPolicy | GoalActorPolicy

    def __init__(
        self,
        policy: str | type[DiscreteGoalPolicy | GoalActorPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        random_episodes: int = 200,
        episode_length: int | None = None,
        batch_size: int = 256,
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
        torch_threads: int | None = 1,
        _init_setup_model: bool = True,
    ):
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
            torch_threads=torch_threads,
        )
        self.random_episodes = random_episodes
        self.episode_length = episode_length
        self.learning_starts = random_warmup_steps(self.env, random_episodes, episode_length)
        if _init_setup_model:
            self._setup_model()

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        observations, actions, goals = map(self._as_tensor, self.replay_buffer.sample_hindsight(batch_size))
        if isinstance(self.action_space, spaces.Discrete):
            loss = gcsl_loss_discrete(self.policy.action_logits(observations, goals), actions)
        else:
            loss = gcsl_loss_continuous(self.policy.actor(self.policy.state_goal(observations, goals)), actions)
        self._minimise(loss, self._optimizers())
        return {"loss": loss.item()}
