"""The interface of a distance over the goal space; GCSL-NF's L_o targets p(s_T, g) come from one of them.

``proximity(x, x')`` is in [0, 1] (1 = close: an inverse distance, as in the paper's Table 2);
``sample(buffer, batch_size, env)`` draws the distance's own training batch through the episode
buffer's public samplers and ``loss(batch)`` trains it with its own optimizer.
"""

from __future__ import annotations

from typing import Any, cast

import torch as th
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.vec_env import VecNormalize
from torch import nn

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.torch_layers import OptimizerFactory, default_optimizer_kwargs


class GoalDistance(nn.Module):
    """An (inverse) distance between goals, trained from the episode buffer with its own optimizer.

    :param goal_dim: size of a (flattened) goal.
    :param lr_schedule: learning rate schedule (its value at progress 1 builds the optimizer).
    :param optimizer_class: the optimizer (Adam).
    :param optimizer_kwargs: its keyword arguments (None: Adam runs fused).
    """

    def __init__(
        self,
        goal_dim: int,
        lr_schedule: Schedule,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ):
        super().__init__()
        self.goal_dim = goal_dim
        self.optimizer_class = optimizer_class
        self.optimizer_kwargs = default_optimizer_kwargs(optimizer_class, optimizer_kwargs)
        self._lr_schedule = lr_schedule

    def _make_optimizer(self) -> None:
        """Subclasses call this once their networks exist."""
        optimizer_class = cast(OptimizerFactory, self.optimizer_class)  # Optimizer's own __init__ takes no lr
        self.optimizer = optimizer_class(self.parameters(), lr=self._lr_schedule(1), **self.optimizer_kwargs)

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        """p(x, x') in [0, 1] for each row of two (batch, goal_dim) tensors, shape (batch,)."""
        raise NotImplementedError

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int, env: VecNormalize | None = None) -> Any:
        """This distance's training batch (tensors), about ``batch_size`` goal pairs, drawn through the buffer's
        public samplers (goals normalised as the policy sees them when ``env`` is a ``VecNormalize``)."""
        raise NotImplementedError

    def loss(self, batch: Any) -> th.Tensor:
        """The training loss on ``batch`` (one of ``sample``'s), a scalar for this distance's ``optimizer``."""
        raise NotImplementedError

    def loss_and_proximity(self, batch: Any, x: th.Tensor, x_prime: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The training loss and, without gradient, p(x, x'), in the order the distance defines them (before its
        update, as p_phi's; after it, as the successor distance's, normalised by the batch's quantile)."""
        raise NotImplementedError
