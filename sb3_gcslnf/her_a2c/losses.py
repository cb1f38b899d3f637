"""HER A2C's actor loss (paper appendix A, eq. 15); the critic's TD loss (eq. 16) is ``common.td_algorithm``'s."""

from __future__ import annotations

import torch as th


def a2c_actor_loss(log_probs: th.Tensor, advantages: th.Tensor) -> th.Tensor:
    # eq. 15: E[-log pi(a_t | s_t, g) * (r_t + gamma * V(s_{t+1}, g) - V(s_t, g))], the advantage held fixed
    return -(log_probs * advantages.detach()).mean()
