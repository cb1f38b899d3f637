"""HER A2C's actor loss (paper appendix A, eq. 15); the critic's TD loss (eq. 16) is ``common.td_algorithm``'s."""

from __future__ import annotations

import torch as th


def a2c_actor_loss(log_probs: th.Tensor, advantages: th.Tensor) -> th.Tensor:
    """Eq. 15: E[-log pi(a_t | s_t, g) * (r_t + gamma * V(s_{t+1}, g) - V(s_t, g))], the advantage held fixed.

    :param log_probs: log pi(a_t | s_t, g) of the replayed actions, shape (B,).
    :param advantages: the advantages (no gradient flows into them), shape (B,).
    """
    return -(log_probs * advantages.detach()).mean()


def policy_entropy(log_pi: th.Tensor) -> th.Tensor:
    """Mean entropy H(pi(. | s, g)) = -sum_a pi(a) log pi(a) over the rows of the (B, n_actions) log-policy
    (not in the paper: the bonus of SB3's A2C, ``ent_coef``)."""
    return -(log_pi.exp() * log_pi).sum(dim=1).mean()
