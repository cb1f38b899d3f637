"""SimCLR-TT distance (paper section 6.2, eq. 12, Table 2): cosine similarity of learned representations."""

from __future__ import annotations

from typing import Any

import torch as th
import torch.nn.functional as F
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.vec_env import VecNormalize
from torch import nn

from sb3_gcslnf.common.episode_buffer import DistancePairs, EpisodeReplayBuffer
from sb3_gcslnf.common.torch_layers import mlp
from sb3_gcslnf.distances.base import GoalDistance
from sb3_gcslnf.distances.learned import LearnedDistance


def nt_xent_loss(anchors: th.Tensor, positives: th.Tensor, temperature: float) -> th.Tensor:
    """Eq. 12 (NT-Xent) over 2B views: row k's positive is its partner (anchor i <-> positive i), its negatives
    are the other 2B - 2 views; the denominator sums over all 2B - 1 views but k itself, as in SimCLR.

    :param anchors: representations z(x_i), shape (B, d).
    :param positives: representations z(x'_i) of their temporal neighbours, shape (B, d).
    :param temperature: tau, dividing the cosine similarities.
    """
    views = F.normalize(th.cat([anchors, positives]), dim=1)
    similarity = views @ views.T / temperature
    n = len(anchors)
    similarity = similarity.masked_fill(th.eye(2 * n, dtype=th.bool, device=views.device), float("-inf"))
    partner = th.cat([th.arange(n, 2 * n), th.arange(n)]).to(views.device)
    return F.cross_entropy(similarity, partner)


class SimCLRTTDistance(GoalDistance):
    """p_TT(x, x') = (1 + cos(z(x), z(x'))) / 2 with an encoder z trained by NT-Xent on temporal neighbours.

    Positive pairs are the p_phi D+ pairs (eq. 6: a state and its triangle-kernel neighbour, which may be the
    state itself); negatives are the batch's other states.

    :param goal_dim: size of a (flattened) goal.
    :param lr_schedule: learning rate schedule of its optimizer.
    :param threshold: n, half-width of the triangle kernel that draws the temporal neighbour (5, as for p_phi).
    :param temperature: NT-Xent temperature; 1.0 is eq. 12 as written (plain cosine similarities).
    :param representation_dim: size of z(x) (64).
    :param net_arch: hidden layers of the encoder (the paper's [400, 300]).
    :param activation_fn: activation after each hidden layer (SiLU).
    :param optimizer: ``optimizer_class`` and ``optimizer_kwargs``, as in ``GoalDistance``.
    """

    def __init__(
        self,
        goal_dim: int,
        lr_schedule: Schedule,
        threshold: int = 5,
        temperature: float = 1.0,
        representation_dim: int = 64,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.SiLU,
        **optimizer: Any,
    ):
        super().__init__(goal_dim, lr_schedule, **optimizer)
        if int(threshold) < 1 or temperature <= 0:
            raise ValueError(f"need threshold >= 1 step and temperature > 0, got {threshold!r} and {temperature!r}")
        self.threshold = int(threshold)
        self.temperature = float(temperature)
        self.encoder = mlp(goal_dim, representation_dim, net_arch, activation_fn)
        self._make_optimizer()

    def embed(self, x: th.Tensor) -> th.Tensor:
        """z(x) for each row of a (batch, goal_dim) tensor, shape (batch, representation_dim)."""
        return self.encoder(x.flatten(1).float())

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return (1 + F.cosine_similarity(self.embed(x), self.embed(x_prime), dim=1)) / 2

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int, env: VecNormalize | None = None) -> DistancePairs:
        """``batch_size // 2`` (anchor, temporal neighbour) pairs, i.e. ``batch_size`` states through the encoder;
        only the D+ pairs (``anchors``, ``near``) are used."""
        return buffer.sample_distance_pairs(max(batch_size // 2, 2), self.threshold, env)

    def loss(self, batch: DistancePairs) -> th.Tensor:
        """Eq. 12's NT-Xent on the D+ pairs: each anchor's temporal neighbour is its positive, the batch's other
        states are its negatives."""
        return nt_xent_loss(self.embed(batch.anchors), self.embed(batch.near), self.temperature)

    loss_and_proximity = LearnedDistance.loss_and_proximity  # the targets from p before its update, as p_phi's
