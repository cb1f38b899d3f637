"""GCSL-NF's losses (paper section 3.2 and 5.4.1), on logits: Q = sigmoid(logit), H = binary cross entropy."""

from __future__ import annotations

import torch as th
import torch.nn.functional as F


def loss_plus(taken_logits: th.Tensor, negative_logits: th.Tensor, alpha: float) -> th.Tensor:
    """Eq. 2 / eq. 10: E[H(Q(a_t | s_t, g'), 1) + alpha * sum_a H(Q(a | s_t, g'), 0)] on hindsight tuples.

    Discrete actions (eq. 2): every action is a regularising negative; Box actions (eq. 10): the actor's
    action pi(s_t, g') is the one negative.

    :param taken_logits: logits of Q(a_t | s_t, g'), shape (B,).
    :param negative_logits: logits of the negatives, shape (B, K): K = n_actions (eq. 2) or 1 (eq. 10).
    :param alpha: weight of the negatives (0.2, appendix B).
    """
    return (F.softplus(-taken_logits) + alpha * F.softplus(negative_logits).sum(dim=1)).mean()


def loss_original(taken_logits: th.Tensor, target: th.Tensor, steps_to_end: th.Tensor, gamma: float) -> th.Tensor:
    """Eq. 4: E[gamma^(T - t) * H(Q(a_t | s_t, g), p(s_T, g))] on original-goal tuples.

    :param taken_logits: logits of Q(a_t | s_t, g) for the original desired goal g, shape (B,).
    :param target: p(s_T, g) of each row's episode, shape (B,), in [0, 1].
    :param steps_to_end: T - t, shape (B,).
    :param gamma: discount of the weight (0.98).
    """
    cross_entropy = F.binary_cross_entropy_with_logits(taken_logits, target, reduction="none")
    return (gamma ** steps_to_end.float() * cross_entropy).mean()


def feedback_loss(plus: th.Tensor, original: th.Tensor, beta_plus: float, beta_original: float) -> th.Tensor:
    """Eq. 5: beta_1 * L+ + beta_2 * L_o, both scalars."""
    return beta_plus * plus + beta_original * original


def actor_loss(policy_action_logits: th.Tensor) -> th.Tensor:
    """Eq. 11: E[-Q(pi(s, g), s, g)].

    :param policy_action_logits: logits of Q(pi(s, g), s, g), shape (B,).
    """
    return -th.sigmoid(policy_action_logits).mean()


def action_penalty(policy_actions: th.Tensor, weight: float) -> th.Tensor:
    """Not in the paper: the original HER's ``action_l2``, weight * E[||pi(s, g)||^2 / action_dim], added to eq. 11.

    :param policy_actions: pi(s, g) in [-1, 1], shape (B, action_dim).
    :param weight: 0 leaves eq. 11 as the paper has it.
    """
    return weight * policy_actions.square().mean()


def pre_activation_penalty(pre_activation: th.Tensor, weight: float) -> th.Tensor:
    """Not in the paper: weight * E[||u||^2 / action_dim] of the actor's pre-activation u (pi = tanh(u)), added to
    eq. 11, so that a saturated tanh, whose gradient vanishes, is pulled back inside.

    :param pre_activation: u, shape (B, action_dim).
    :param weight: 0 leaves eq. 11 as the paper has it.
    """
    return weight * pre_activation.square().mean()


def imitation_penalty(policy_actions: th.Tensor, taken_actions: th.Tensor, weight: float) -> th.Tensor:
    """Not in the paper: weight * E[||pi(s_t, g') - a_t||^2 / action_dim] on hindsight rows (behaviour cloning of
    the actions that reached g', as GCSL's eq. 1 imitates them), added to eq. 11.

    :param policy_actions: pi(s_t, g') of the hindsight rows, shape (B, action_dim).
    :param taken_actions: a_t of the same rows, shape (B, action_dim).
    :param weight: 0 leaves eq. 11 as the paper has it.
    """
    return weight * (policy_actions - taken_actions.float()).square().mean()
