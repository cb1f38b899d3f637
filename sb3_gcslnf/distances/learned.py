"""The paper's learned distance p_phi (section 3.3, eq. 6-9)."""

from __future__ import annotations

from typing import Any, cast

import torch as th
import torch.nn.functional as F
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.vec_env import VecNormalize
from torch import nn

from sb3_gcslnf.common.episode_buffer import DistancePairs, EpisodeReplayBuffer
from sb3_gcslnf.common.normalization import RunningNormalizer
from sb3_gcslnf.common.torch_layers import mlp
from sb3_gcslnf.distances.base import GoalDistance


def contrastive_distance_loss(
    near: th.Tensor, far: th.Tensor, other: th.Tensor, far_mask: th.Tensor, weights: tuple[float, float, float] = (1, 1, 1)
) -> th.Tensor:
    """Eq. 9: -[E_D+ log p + E_D-1 log(1 - p) + E_D-2 log(1 - p)], on logits of p, the three terms weighted
    by ``weights`` (equal in eq. 9).

    :param near: logits of the D+ pairs (eq. 6), shape (B,).
    :param far: logits of the D-1 pairs (eq. 7), shape (B,); rows with ``far_mask`` 0 do not count.
    :param other: logits of the D-2 pairs (eq. 8), shape (B,).
    :param far_mask: 1 where the anchor has a D-1 partner, else 0, shape (B,).
    """
    in_episode = (F.softplus(far) * far_mask).sum() / far_mask.sum().clamp(min=1.0)
    return weights[0] * F.softplus(-near).mean() + weights[1] * in_episode + weights[2] * F.softplus(other).mean()


class LearnedDistance(GoalDistance):
    """The paper's p_phi: a logistic MLP on concat(x, x') trained by NCE on temporal neighbourhoods.

    :param goal_dim: size of a (flattened) goal.
    :param lr_schedule: learning rate schedule of its optimizer.
    :param threshold: n, the temporal neighbourhood (half-width of the triangle kernel of D+ and the
        minimum step distance of D-1 negatives); 5 in the paper.
    :param pairs_per_step: pairs per gradient step, a third of each kind (None: the algorithm's batch size; the
        paper gives no number).
    :param term_weights: weights of the D+, D-1 and D-2 terms of eq. 9 ((1, 1, 1): eq. 9 as written).
    :param net_arch: hidden layers (the paper's [400, 300]).
    :param activation_fn: activation after each hidden layer (SiLU).
    :param normalize_inputs: normalise both goals with the running mean and std of the goals it trains on, clipped
        (``RunningNormalizer``; not in the paper: False, the raw goals).
    :param optimizer: ``optimizer_class`` and ``optimizer_kwargs``, as in ``GoalDistance``.
    """

    def __init__(
        self,
        goal_dim: int,
        lr_schedule: Schedule,
        threshold: int = 5,
        pairs_per_step: int | None = None,
        term_weights: tuple[float, float, float] = (1.0, 1.0, 1.0),
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.SiLU,
        normalize_inputs: bool = False,
        **optimizer: Any,
    ):
        super().__init__(goal_dim, lr_schedule, **optimizer)
        if int(threshold) < 1:
            raise ValueError(f"threshold n must be a positive number of steps, got {threshold!r}")
        if pairs_per_step is not None and int(pairs_per_step) < 3:
            raise ValueError(f"pairs_per_step must be at least 3 (one pair of each kind), got {pairs_per_step!r}")
        if len(term_weights) != 3 or min(term_weights) < 0:
            raise ValueError(f"term_weights must be three non-negative weights (D+, D-1, D-2), got {term_weights!r}")
        self.threshold = int(threshold)
        self.pairs_per_step = pairs_per_step
        self.term_weights = cast(tuple[float, float, float], tuple(float(w) for w in term_weights))  # three, checked above
        self.net = mlp(2 * goal_dim, 1, net_arch, activation_fn)
        self.normalize_inputs = bool(normalize_inputs)
        self.input_normalizer = RunningNormalizer(goal_dim) if normalize_inputs else nn.Identity()
        self._make_optimizer()

    def logits(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        """Logit of p(x, x'), shape (batch,)."""
        pair = th.cat([self.input_normalizer(x).flatten(1).float(), self.input_normalizer(x_prime).flatten(1).float()], 1)
        return self.net(pair).squeeze(1)

    def proximity(self, x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return th.sigmoid(self.logits(x, x_prime))

    def sample(self, buffer: EpisodeReplayBuffer, batch_size: int, env: VecNormalize | None = None) -> DistancePairs:
        """``pairs_per_step`` (else ``batch_size``) pairs: a third each from D+, D-1 and D-2 around shared anchors."""
        return buffer.sample_distance_pairs(max((self.pairs_per_step or batch_size) // 3, 1), self.threshold, env)

    def loss(self, batch: DistancePairs) -> th.Tensor:
        """Eq. 9 on ``batch``: p pushed to 1 on the D+ pairs, to 0 on the D-1 pairs (where the episode has one) and
        the D-2 pairs. With ``normalize_inputs``, the batch's goals update the running statistics first."""
        partners = th.cat([batch.near, batch.far, batch.other_episode])
        if self.normalize_inputs:
            cast(RunningNormalizer, self.input_normalizer).update(th.cat([batch.anchors, partners]))
        near, far, other = self.logits(th.cat([batch.anchors] * 3), partners).split(len(batch.anchors))
        return contrastive_distance_loss(near, far, other, batch.has_far_partner.float(), self.term_weights)

    def loss_and_proximity(self, batch: DistancePairs, x: th.Tensor, x_prime: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """Eq. 9's loss and, without gradient, p(x, x') before this update: the L_o targets of eq. 4."""
        with th.no_grad():
            proximity = self.proximity(x, x_prime)
        return self.loss(batch), proximity
