"""HER A2C's actor loss (paper appendix A, eq. 15); the critic's TD loss (eq. 16) is ``common.td_algorithm``'s."""

from __future__ import annotations

import torch as th


def a2c_actor_loss(log_probs: th.Tensor, advantages: th.Tensor, weights: th.Tensor | None = None) -> th.Tensor:
    """Eq. 15: E[-log pi(a_t | s_t, g) * (r_t + gamma * V(s_{t+1}, g) - V(s_t, g))], the advantage held fixed.

    :param log_probs: log pi(a_t | s_t, g) of the replayed actions, shape (B,).
    :param advantages: the advantages (no gradient flows into them), shape (B,).
    :param weights: optional per-row weights, e.g. truncated importance ratios (None: eq. 15 as written).
    """
    weighted = advantages.detach() if weights is None else weights.detach() * advantages.detach()
    return -(log_probs * weighted).mean()


def policy_entropy(log_pi: th.Tensor) -> th.Tensor:
    """Mean entropy H(pi(. | s, g)) = -sum_a pi(a) log pi(a) over the rows of the (B, n_actions) log-policy
    (not in the paper: the bonus of SB3's A2C, ``ent_coef``)."""
    return -(log_pi.exp() * log_pi).sum(dim=1).mean()


def truncated_importance_ratios(log_probs: th.Tensor, behaviour_log_probs: th.Tensor, clip: float) -> th.Tensor:
    """min(clip, pi(a_t | s_t, g) / mu(a_t | s_t, g)), detached (not in the paper: the truncated ratios of
    off-policy actor-critics such as ACER and V-trace). As pi(a) -> 0 the ratio -> 0, so replayed actions with a
    negative advantage stop pushing their log-probability down once the policy has left them.

    :param log_probs: log pi(a_t | s_t, g) now, shape (B,).
    :param behaviour_log_probs: log mu(a_t | s_t, g) when the action was taken, shape (B,).
    :param clip: the truncation (1: never weigh a row up).
    """
    return (log_probs.detach() - behaviour_log_probs).exp().clamp(max=clip)


def normalized(advantages: th.Tensor) -> th.Tensor:
    """The advantages with zero mean and unit std over the batch (not in the paper; as SB3's PPO has it)."""
    return (advantages - advantages.mean()) / (advantages.std() + 1e-8)
