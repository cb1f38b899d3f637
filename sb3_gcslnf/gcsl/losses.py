"""GCSL's losses (appendix A; section 5.4.2 for continuous actions) on hindsight tuples (s_t, a_t, g')."""

from __future__ import annotations

import torch as th
import torch.nn.functional as F


def gcsl_loss_discrete(logits: th.Tensor, actions: th.Tensor) -> th.Tensor:
    # appendix A (GCSL): E[-log pi(a_t | s_t, g')], pi = softmax(logits)
    return F.cross_entropy(logits, actions.long().view(-1))


def gcsl_loss_continuous(policy_actions: th.Tensor, actions: th.Tensor) -> th.Tensor:
    # section 5.4.2 (regression): mean squared error between pi(s_t, g') and a_t, over rows and action dimensions
    return F.mse_loss(policy_actions, actions.float())
