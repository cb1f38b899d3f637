"""Successor-representation distance (paper section 6.2, eq. 13, Table 2), over the goal space."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import polyak_update
from torch import nn

from sb3_gcslnf.common.distance import GoalDistance
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.policies import DEFAULT_NET_ARCH, mlp


def successor_td_target(same: th.Tensor, bootstrap: th.Tensor, next_value: th.Tensor, gamma: float) -> th.Tensor:
    # eq. 13: M(s_t, s') <- 1[s_t = s'] + gamma * M_target(s_{t+1}, s'), no bootstrap after a true termination
    return same.float() + gamma * bootstrap.float() * next_value


class SuccessorDistance(GoalDistance):
    """p_SR(x, x') = min(M(x, x') / M_hat, 1), with M(x, x') (an MLP on concat(x, x')) learned by TD (eq. 13).

    Each TD row is a transition (x_t, x_{t+1}) of achieved goals and a query state x'. Continuous goals are
    never equal by chance, so a third of the rows query x' = x_t itself (indicator 1), a third a uniform state of
    the same episode (past or future, so that TD propagates occupancy along the trajectory) and a third a
    uniform state of the buffer; the indicator is exact equality, which also serves discrete goal spaces.
    Episodes ending by time limit bootstrap; a true termination does not.

    M_hat is the 0.95-quantile of M over the current training batch, refreshed by every ``loss`` call and kept
    as a buffer (saved with the state dict) for ``proximity`` calls between updates. Every ``loss`` call also
    moves the target network towards M by ``tau``. Negative M are clipped, so p_SR lies in [0, 1].

    :param gamma: discount of the successor representation (0.9: occupancy over about 10 steps).
    :param tau: Polyak coefficient of the target network per update.
    :param quantile: the normaliser's quantile (0.95, Table 2).
    """

    def __init__(
        self,
        goal_dim: int,
        lr_schedule: Schedule,
        gamma: float = 0.9,
        tau: float = 0.005,
        quantile: float = 0.95,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.SiLU,
        **optimizer: Any,
    ):
        super().__init__(goal_dim, lr_schedule, **optimizer)
        if not (0 <= gamma < 1 and 0 < tau <= 1 and 0 < quantile <= 1):
            raise ValueError(f"need 0 <= gamma < 1, 0 < tau <= 1 and 0 < quantile <= 1, got {gamma}, {tau}, {quantile}")
        self.gamma, self.tau, self.quantile = float(gamma), float(tau), float(quantile)
        self.net = mlp(2 * goal_dim, 1, list(DEFAULT_NET_ARCH if net_arch is None else net_arch), activation_fn)
        self.target_net = copy.deepcopy(self.net).requires_grad_(False)  # no gradient: the optimizer skips it
        self.register_buffer("m_hat", th.ones(()))
        self._make_optimizer()

    def occupancy(self, x: th.Tensor, x_prime: th.Tensor, net: nn.Module | None = None) -> th.Tensor:
        """M(x, x') per row (``net``: the online network by default)."""
        return (net or self.net)(th.cat([x.flatten(1).float(), x_prime.flatten(1).float()], dim=1)).squeeze(1)

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return (self.occupancy(x, x_prime) / self.m_hat).clamp(0.0, 1.0)

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int) -> dict[str, th.Tensor]:
        n = max(batch_size // 3, 1)
        index = buffer.sample_transitions(n)
        state, next_state = buffer.achieved_goals(index, index.step), buffer.achieved_goals(index, index.step + 1)
        same_episode = buffer.achieved_goals(index, (np.random.rand(n) * (index.length + 1)).astype(np.int64))
        anywhere = buffer.sample_transitions(n)
        anywhere = buffer.achieved_goals(anywhere, (np.random.rand(n) * (anywhere.length + 1)).astype(np.int64))
        terminated = buffer.dones[index.position, index.env] * (1 - buffer.timeouts[index.position, index.env])
        arrays = {
            "states": np.concatenate([state] * 3),
            "next_states": np.concatenate([next_state] * 3),
            "queries": np.concatenate([state, same_episode, anywhere]),
            "bootstrap": np.tile(1.0 - terminated, 3).astype(np.float32),
        }
        return {key: self._to_tensor(value) for key, value in arrays.items()}

    def loss(self, batch: dict[str, th.Tensor]) -> th.Tensor:
        states, queries = batch["states"], batch["queries"]
        with th.no_grad():
            polyak_update(self.net.parameters(), self.target_net.parameters(), self.tau)
            next_value = self.occupancy(batch["next_states"], queries, self.target_net)
            same = (states.flatten(1) == queries.flatten(1)).all(dim=1)
            target = successor_td_target(same, batch["bootstrap"], next_value, self.gamma)
        value = self.occupancy(states, queries)
        self.m_hat.copy_(th.quantile(value.detach(), self.quantile).clamp(min=1e-6))
        return F.mse_loss(value, target)

    def loss_and_proximity(self, batch: Any, x: th.Tensor, x_prime: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The loss first, so that p(x, x') is normalised by this batch's quantile (Table 2)."""
        loss = self.loss(batch)
        with th.no_grad():
            return loss, self.proximity(x, x_prime)
