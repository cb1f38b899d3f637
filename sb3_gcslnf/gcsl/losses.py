"""GCSL's losses (appendix A; section 5.4.2 for continuous actions) on hindsight tuples (s_t, a_t, g')."""

from __future__ import annotations

import torch as th
import torch.nn.functional as F


def gcsl_loss_discrete(logits: th.Tensor, actions: th.Tensor) -> th.Tensor:
    """Appendix A (GCSL): E[-log pi(a_t | s_t, g')], pi = softmax(logits).

    :param logits: softmax logits of every action, shape (B, n_actions).
    :param actions: the taken actions a_t, shape (B,) or (B, 1).
    """
    return F.cross_entropy(logits, actions.long().view(-1))


def gcsl_loss_continuous(policy_actions: th.Tensor, actions: th.Tensor) -> th.Tensor:
    """Section 5.4.2 (regression): E[||pi(s_t, g') - a_t||^2], averaged over rows and action dimensions.

    :param policy_actions: pi(s_t, g') in [-1, 1], shape (B, action_dim).
    :param actions: the taken actions a_t scaled to [-1, 1], shape (B, action_dim).
    """
    return F.mse_loss(policy_actions, actions.float())
