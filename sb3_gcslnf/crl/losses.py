"""Contrastive GCRL's losses (paper appendix A, eq. 20-21) on the critic's logits f = phi(s, a)^T psi(g)."""

from __future__ import annotations

import torch as th
import torch.nn.functional as F


def binary_nce_loss(logits: th.Tensor) -> th.Tensor:
    """Eq. 20 on a (B, B) matrix f(s_i, a_i, g_j): the diagonal holds the positives (g_i, a future achieved
    goal of row i's episode), the off-diagonal entries the negatives (other rows' goals).

    -[mean_i log sigma(f_ii) + mean_{i != j} log(1 - sigma(f_ij))]: positives and negatives weigh equally, as in
    eq. 20, so the optimal critic is log p(g | s, a) / p(g).

    :param logits: f(s_i, a_i, g_j), shape (B, B), B >= 2.
    """
    positives = logits.diagonal()
    negatives = logits[~th.eye(len(logits), dtype=th.bool, device=logits.device)]
    return F.softplus(-positives).mean() + F.softplus(negatives).mean()


def logsumexp_penalty(logits: th.Tensor) -> th.Tensor:
    """Not in the paper's text: mean_i (logsumexp_j f(s_i, a_i, g_j))^2, which keeps the critic's logits from
    drifting by a constant per row (binary NCE does not fix that offset); weighted by ``logsumexp_coef``.

    :param logits: f(s_i, a_i, g_j), shape (B, B).
    """
    return th.logsumexp(logits, dim=1).square().mean()


def logits_accuracy(logits: th.Tensor) -> th.Tensor:
    """Fraction of rows of the (B, B) logits whose own goal scores highest among the batch's goals."""
    return (logits.argmax(dim=1) == th.arange(len(logits), device=logits.device)).float().mean()


def actor_loss(policy_action_logits: th.Tensor) -> th.Tensor:
    """Eq. 21: the actor maximises E[f(s, pi(s, g), g)].

    :param policy_action_logits: f(s, pi(s, g), g) per row, shape (B,).
    """
    return -policy_action_logits.mean()
