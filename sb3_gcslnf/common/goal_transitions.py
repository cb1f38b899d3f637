"""TD transitions with relabelled goals, for the value-learning baselines (W-GCSL, HER A2C)."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import torch as th
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer, future_states, normalised
from sb3_gcslnf.common.samples import EpisodeIndex

RewardFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (next achieved goals, goals) -> rewards, batched


class GoalTransitions(NamedTuple):
    """TD transitions (s_t, a_t, r_t, s_{t+1}, g), as tensors.

    Relabelled rows take as goal the achieved goal of a state i, t < i <= T, of the same episode (``goal_offsets``
    = i - t); the others keep the original desired goal (``goal_offsets`` = 0). ``next_achieved_goals`` is the
    achieved goal of s_{t+1}, the reward function's input; ``terminated`` is True only where the env terminated (a
    time limit is none); ``behaviour_log_probs``, log mu(a_t | s_t, g) of the policy that acted, where the buffer
    records it (HER A2C's), else None.
    """

    observations: th.Tensor
    actions: th.Tensor
    next_observations: th.Tensor
    goals: th.Tensor
    next_achieved_goals: th.Tensor
    rewards: th.Tensor
    goal_offsets: th.Tensor
    relabelled: th.Tensor
    terminated: th.Tensor
    behaviour_log_probs: th.Tensor | None = None


class GoalTransitionBuffer(EpisodeReplayBuffer):
    """The episode buffer with ``sample_goal_transitions``; the parameters are ``EpisodeReplayBuffer``'s."""

    def sample_goal_transitions(
        self, batch_size: int, relabel_fraction: float, reward_function: RewardFunction, env: VecNormalize | None = None
    ) -> GoalTransitions:
        """Transitions of finished episodes, each relabelled with probability ``relabel_fraction`` with a future
        achieved goal, state i ~ U{t+1..T} (HER's "future" strategy), else keeping its desired goal.
        ``reward_function(next achieved goals, goals)`` gives the rewards, one batched call on raw numpy goals."""
        return self._goal_transitions(self.sample_transitions(batch_size), relabel_fraction, reward_function, env)

    def _goal_transitions(
        self, index: EpisodeIndex, relabel_fraction: float, reward_function: RewardFunction, env: VecNormalize | None
    ) -> GoalTransitions:
        relabelled = np.random.rand(len(index.position)) < relabel_fraction
        future_state = future_states(index)
        observations, actions = self.observations_and_actions(index, env)
        desired = self.observations["desired_goal"][index.position, index.env]
        rows = relabelled.reshape(-1, *([1] * (desired.ndim - 1)))  # a row mask over goals of any shape
        goals = np.where(rows, self.achieved_goals(index, future_state), desired)
        next_achieved_goals = self.next_observations["achieved_goal"][index.position, index.env]
        rewards = np.asarray(reward_function(next_achieved_goals, goals), dtype=np.float32)
        next_observations = self.next_observations["observation"][index.position, index.env]
        arrays = (
            observations,
            actions,
            normalised(next_observations, "observation", env),
            normalised(goals, "desired_goal", env),
            normalised(next_achieved_goals, "desired_goal", env),
            rewards if env is None else env.normalize_reward(rewards).astype(np.float32),
            np.where(relabelled, future_state - index.step, 0),
            relabelled,
            self.terminated(index),
        )
        return GoalTransitions(*(self.to_torch(array, copy=False) for array in arrays))
