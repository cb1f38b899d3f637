"""GCSL-NF's losses (paper section 3.2 and 5.4.1), on logits: Q = sigmoid(logit), H = binary cross entropy."""

from __future__ import annotations

import torch as th
import torch.nn.functional as F


def loss_plus_discrete(logits: th.Tensor, actions: th.Tensor, alpha: float) -> th.Tensor:
    # eq. 2: E[H(Q(a_t | s_t, g'), 1) + alpha * sum_a H(Q(a | s_t, g'), 0)]
    taken = logits.gather(1, actions.long().view(-1, 1)).squeeze(1)
    return (F.softplus(-taken) + alpha * F.softplus(logits).sum(dim=1)).mean()


def loss_plus_continuous(taken_logits: th.Tensor, policy_logits: th.Tensor, alpha: float) -> th.Tensor:
    # eq. 10: E[H(Q(a_t, s_t, g'), 1) + alpha * H(Q(pi(s_t, g'), s_t, g'), 0)]
    return (F.softplus(-taken_logits) + alpha * F.softplus(policy_logits)).mean()


def loss_original(taken_logits: th.Tensor, target: th.Tensor, steps_to_end: th.Tensor, gamma: float) -> th.Tensor:
    # eq. 4: E[gamma^(T - t) * H(Q(a_t | s_t, g), p(s_T, g))]
    cross_entropy = F.binary_cross_entropy_with_logits(taken_logits, target, reduction="none")
    return (gamma ** steps_to_end.float() * cross_entropy).mean()


def actor_loss(policy_action_logits: th.Tensor) -> th.Tensor:
    # eq. 11: E[-Q(pi(s, g), s, g)]
    return -th.sigmoid(policy_action_logits).mean()
