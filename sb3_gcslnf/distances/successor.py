"""Successor-representation distance (paper section 6.2, eq. 13, Table 2), over the goal space."""

from __future__ import annotations

import copy
from typing import Any, NamedTuple

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import polyak_update
from stable_baselines3.common.vec_env import VecNormalize
from torch import nn

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer, normalised, uniform_states
from sb3_gcslnf.common.torch_layers import concat_state_goal, mlp
from sb3_gcslnf.distances.base import GoalDistance


class SuccessorBatch(NamedTuple):
    """TD rows of eq. 13: transitions (x_t, x_{t+1}) of achieved goals, a query state x' each, and 0 where the
    env terminated at t + 1 (no bootstrap), else 1."""

    states: th.Tensor
    next_states: th.Tensor
    queries: th.Tensor
    bootstrap: th.Tensor


def successor_td_target(same: th.Tensor, bootstrap: th.Tensor, next_value: th.Tensor, gamma: float) -> th.Tensor:
    """Eq. 13: M(s_t, s') <- 1[s_t = s'] + gamma * M_target(s_{t+1}, s'), no bootstrap after a true termination.

    :param same: whether s_t equals the query s', shape (B,).
    :param bootstrap: 1 where s_{t+1} continues the episode (no termination), shape (B,).
    :param next_value: M_target(s_{t+1}, s'), shape (B,).
    """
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

    :param goal_dim: size of a (flattened) goal.
    :param lr_schedule: learning rate schedule of its optimizer.
    :param gamma: discount of the successor representation (0.9: occupancy over about 10 steps).
    :param tau: Polyak coefficient of the target network per update.
    :param quantile: the normaliser's quantile (0.95, Table 2).
    :param net_arch: hidden layers of M (the paper's [400, 300]).
    :param activation_fn: activation after each hidden layer (SiLU).
    :param optimizer: ``optimizer_class`` and ``optimizer_kwargs``, as in ``GoalDistance``.
    """

    m_hat: th.Tensor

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
        self.net = mlp(2 * goal_dim, 1, net_arch, activation_fn)
        self.target_net = copy.deepcopy(self.net).requires_grad_(False)  # no gradient: the optimizer skips it
        self.register_buffer("m_hat", th.ones(()))
        self._make_optimizer()

    def occupancy(self, x: th.Tensor, x_prime: th.Tensor, net: nn.Module | None = None) -> th.Tensor:
        """M(x, x') per row (``net``: the online network by default)."""
        return (net or self.net)(concat_state_goal(x, x_prime)).squeeze(1)

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return (self.occupancy(x, x_prime) / self.m_hat).clamp(0.0, 1.0)

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int, env: VecNormalize | None = None) -> SuccessorBatch:
        """``batch_size // 3`` transitions, each queried three times: at x_t itself, at a uniform state of its
        episode and at a state drawn from the whole buffer."""
        index = buffer.sample_transitions(max(batch_size // 3, 1))
        same_episode = buffer.achieved_goals(index, uniform_states(index.length))
        elsewhere = buffer.sample_transitions(len(index.position))  # a transition's episode, then a state of it
        anywhere = buffer.achieved_goals(elsewhere, uniform_states(elsewhere.length))
        states, next_states = (buffer.achieved_goals(index, step) for step in (index.step, index.step + 1))

        def goals(*arrays: np.ndarray) -> th.Tensor:
            return th.cat([buffer.to_torch(normalised(array, "desired_goal", env), copy=False) for array in arrays])

        bootstrap = buffer.to_torch(~buffer.terminated(index), copy=False).float().repeat(3)
        return SuccessorBatch(goals(states, states, states), goals(next_states, next_states, next_states),
                              goals(states, same_episode, anywhere), bootstrap)  # fmt: skip

    def loss(self, batch: SuccessorBatch) -> th.Tensor:
        """Eq. 13's TD loss of M on ``batch``; it also moves the target network by ``tau`` and sets M_hat to this
        batch's quantile."""
        states, queries = batch.states, batch.queries
        with th.no_grad():
            polyak_update(self.net.parameters(), self.target_net.parameters(), self.tau)
            next_value = self.occupancy(batch.next_states, queries, self.target_net)
            same = (states.flatten(1) == queries.flatten(1)).all(dim=1)
            target = successor_td_target(same, batch.bootstrap, next_value, self.gamma)
        value = self.occupancy(states, queries)
        self.m_hat.copy_(th.quantile(value.detach(), self.quantile).clamp(min=1e-6))
        return F.mse_loss(value, target)

    def loss_and_proximity(self, batch: SuccessorBatch, x: th.Tensor, x_prime: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The loss first, so that p(x, x') is normalised by this batch's quantile (Table 2)."""
        loss = self.loss(batch)
        with th.no_grad():
            return loss, self.proximity(x, x_prime)
