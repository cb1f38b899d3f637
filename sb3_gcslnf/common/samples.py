"""The typed batches of the episode buffer's samplers (as SB3's ``type_aliases`` holds its buffers' samples): named
tuples of tensors, ``EpisodeIndex`` of numpy arrays."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import torch as th


class EpisodeIndex(NamedTuple):
    """Where sampled transitions live (numpy arrays): buffer position, env column, episode start, length T, step t."""

    position: np.ndarray
    env: np.ndarray
    start: np.ndarray
    length: np.ndarray
    step: np.ndarray


class HindsightSamples(NamedTuple):
    """(s_t, a_t, g' = achieved goal of state i > t), eq. 1, as tensors of (batch, ...)."""

    observations: th.Tensor
    actions: th.Tensor
    goals: th.Tensor


class OriginalGoalSamples(NamedTuple):
    """(s_t, a_t, g, s_T) with the original desired goal g (eq. 3) and T - t, as tensors."""

    observations: th.Tensor
    actions: th.Tensor
    desired_goals: th.Tensor
    final_achieved_goals: th.Tensor
    steps_to_end: th.Tensor  # T - t, (batch,)


class DistancePairs(NamedTuple):
    """Each anchor's partners, as (batch, goal_dim) tensors: D+ (eq. 6), D-1 (eq. 7), D-2 (eq. 8).
    ``has_far_partner`` is False where the episode is too short for a D-1 partner (that row holds the anchor)."""

    anchors: th.Tensor
    near: th.Tensor
    far: th.Tensor
    other_episode: th.Tensor
    has_far_partner: th.Tensor
