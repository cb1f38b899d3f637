"""The typed batches the episode buffer's samplers return, each a NamedTuple of tensors (of numpy arrays for
``EpisodeIndex``), and the reward function signature of the TD samplers."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, TypeVar

import numpy as np
import torch as th

Samples = TypeVar("Samples", bound=tuple)


class EpisodeIndex(NamedTuple):
    """Where sampled transitions live: buffer position, env column, episode start, length and step t."""

    position: np.ndarray
    env: np.ndarray
    start: np.ndarray
    length: np.ndarray
    step: np.ndarray


class HindsightSamples(NamedTuple):
    """(s_t, a_t, g' = achieved goal at t + i), i > 0 (paper eq. 1), as tensors: (batch, ...) each."""

    observations: th.Tensor
    actions: th.Tensor
    goals: th.Tensor


class OriginalGoalSamples(NamedTuple):
    """(s_t, a_t, s_T, g) with the original desired goal g (paper eq. 3) and T - t, as tensors."""

    observations: th.Tensor
    actions: th.Tensor
    desired_goals: th.Tensor
    final_achieved_goals: th.Tensor
    steps_to_end: th.Tensor  # T - t, (batch,)


class DistancePairs(NamedTuple):
    """Goal pairs for a learned distance, as tensors: each anchor s_i with a D+ partner (eq. 6), a
    same-episode partner more than n steps away (D-1, eq. 7) and a partner from another episode (D-2, eq. 8).
    ``has_far_partner`` is False where the episode is too short for a D-1 partner; those rows carry the
    anchor itself and must be masked.
    """

    anchors: th.Tensor
    near: th.Tensor
    far: th.Tensor
    other_episode: th.Tensor
    has_far_partner: th.Tensor


class GoalTransitions(NamedTuple):
    """TD transitions (s_t, a_t, r_t, s_{t+1}, g) for goal-conditioned value learning, as tensors.

    Relabelled rows take as goal the achieved goal of a state i, t < i <= T, of the same episode
    (``goal_offsets`` = i - t); the other rows keep the original desired goal (``goal_offsets`` = 0).
    ``next_achieved_goals`` is the achieved goal of s_{t+1}, the input of the reward function;
    ``terminated`` is True only where the env terminated (a time limit is not a termination);
    ``behaviour_log_probs`` is log mu(a_t | s_t, g) of the policy that took the action, where the algorithm
    recorded it (HER A2C), else 0.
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
    behaviour_log_probs: th.Tensor


class StateTransitions(NamedTuple):
    """Achieved goals of s_t and s_{t+1}, of a uniform state of the same episode, and whether the env
    terminated at t + 1 (not by time limit), as tensors."""

    states: th.Tensor
    next_states: th.Tensor
    same_episode_states: th.Tensor
    terminated: th.Tensor


RewardFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]
