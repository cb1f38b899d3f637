"""Distance functions over the goal space; GCSL-NF's targets p(s_T, g) come from one of them.

``GoalDistance`` is the interface: ``proximity(x, x')`` in [0, 1] (1 = close, an
inverse distance as in the paper's Table 2), ``sample(buffer, batch_size)``
for its own training batch and ``loss(batch)``. ``LearnedDistance`` is the
paper's p_phi (section 3.3); other measures (SimCLR-TT, successor
representation) subclass ``GoalDistance`` the same way.
"""

from __future__ import annotations

from typing import Any

import torch as th
import torch.nn.functional as F
from stable_baselines3.common.type_aliases import Schedule
from torch import nn

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.policies import DEFAULT_NET_ARCH, default_optimizer_kwargs, mlp


class GoalDistance(nn.Module):
    """An (inverse) distance between goals, trained from the episode buffer with its own optimizer."""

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
        self.optimizer = self.optimizer_class(self.parameters(), lr=self._lr_schedule(1), **self.optimizer_kwargs)

    @property
    def device(self) -> th.device:
        return next(self.parameters()).device

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        """p(x, x') in [0, 1] for each row of two (batch, goal_dim) tensors."""
        raise NotImplementedError

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int) -> Any:
        """This distance's training batch, as tensors on its device."""
        raise NotImplementedError

    def loss(self, batch: Any) -> th.Tensor:
        raise NotImplementedError

    def loss_and_proximity(self, batch: Any, x: th.Tensor, x_prime: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The training loss and, without gradient, p(x, x') before this update; subclasses may fuse the two."""
        with th.no_grad():
            proximity = self.proximity(x, x_prime)
        return self.loss(batch), proximity

    def _to_tensor(self, array) -> th.Tensor:
        return th.as_tensor(array, device=self.device)


def contrastive_distance_loss(near: th.Tensor, far: th.Tensor, other: th.Tensor, far_mask: th.Tensor) -> th.Tensor:
    # eq. 9: -[E_D+ log p + E_D-1 log(1 - p) + E_D-2 log(1 - p)], on logits
    in_episode = (F.softplus(far) * far_mask).sum() / far_mask.sum().clamp(min=1.0)
    return F.softplus(-near).mean() + in_episode + F.softplus(other).mean()


class LearnedDistance(GoalDistance):
    """The paper's p_phi: a logistic MLP on concat(x, x') trained by NCE on temporal neighbourhoods.

    :param threshold: n, the temporal neighbourhood (half-width of the triangle kernel of D+ and the
        minimum step distance of D-1 negatives); 5 in the paper.
    """

    def __init__(
        self,
        goal_dim: int,
        lr_schedule: Schedule,
        threshold: int = 5,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.SiLU,
        **optimizer: Any,
    ):
        super().__init__(goal_dim, lr_schedule, **optimizer)
        if int(threshold) < 1:
            raise ValueError(f"threshold n must be a positive number of steps, got {threshold!r}")
        self.threshold = int(threshold)
        self.net = mlp(2 * goal_dim, 1, list(DEFAULT_NET_ARCH if net_arch is None else net_arch), activation_fn)
        self._make_optimizer()

    def logits(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return self.net(th.cat([x.flatten(1).float(), x_prime.flatten(1).float()], dim=1)).squeeze(1)

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return th.sigmoid(self.logits(x, x_prime))

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int) -> dict[str, th.Tensor]:
        """``batch_size`` pairs: a third each from D+, D-1 and D-2 around shared anchors."""
        pairs = buffer.sample_distance_pairs(max(batch_size // 3, 1), self.threshold)
        return {name: self._to_tensor(value) for name, value in pairs._asdict().items()}

    def loss(self, batch: dict[str, th.Tensor]) -> th.Tensor:
        anchors = batch["anchors"]
        x_prime = th.cat([batch["near"], batch["far"], batch["other_episode"]])
        near, far, other = self.logits(anchors.repeat(3, 1), x_prime).split(len(anchors))
        return contrastive_distance_loss(near, far, other, batch["has_far_partner"].float())
