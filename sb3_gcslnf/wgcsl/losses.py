"""Weighted GCSL's policy loss (paper appendix A, eq. 17-18); V's TD loss (eq. 19) is ``common.td_algorithm``'s."""

from __future__ import annotations

import torch as th


def wgcsl_weights(
    advantages: th.Tensor, goal_offsets: th.Tensor, gamma: float, percentile: float, clip_max: float, low_weight: float
) -> th.Tensor:
    """Eq. 18: w_t = gamma^(i-t) * clip(exp(A), 0, M) * (1 if A >= the batch's percentile of A else low_weight).

    :param advantages: A of each row, shape (B,).
    :param goal_offsets: i - t, steps from s_t to the relabelled goal (0 for the original goal), shape (B,).
    :param percentile: the threshold's percentile of the batch's advantages, in [0, 100].
    :param clip_max: M, the upper clip of exp(A).
    :param low_weight: the weight below the threshold.
    """
    threshold = th.quantile(advantages, percentile / 100.0)
    best_advantage = th.where(advantages >= threshold, 1.0, low_weight)
    return gamma ** goal_offsets.float() * th.exp(advantages).clamp(max=clip_max) * best_advantage


def wgcsl_policy_loss(log_probs: th.Tensor, weights: th.Tensor) -> th.Tensor:
    """Eq. 17: E[-w_t * log pi(a_t | s_t, g)], from log pi(a_t | s_t, g) and w_t, shapes (B,)."""
    return -(weights * log_probs).mean()
