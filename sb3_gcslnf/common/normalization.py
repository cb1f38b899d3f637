"""Running normalisation of network inputs, as the original HER normalises observations and goals (not in the
paper, which does not say how it scales them): an option of GCSL-NF's policies and of its distance p_phi."""

from __future__ import annotations

import torch as th
from gymnasium import spaces
from torch import nn


def unbounded(*inputs: spaces.Space) -> bool:
    """Whether any of ``inputs`` is a Box with an infinite bound: inputs of unknown scale (Fetch's positions in
    metres in the world frame), which a ``RunningNormalizer`` brings to one."""
    return any(isinstance(s, spaces.Box) and not s.is_bounded() for s in inputs)


class RunningNormalizer(nn.Module):
    """(x - mean) / max(std, ``eps``) clipped to [-``clip``, ``clip``], with the running mean and std of every row
    passed to ``update``; the identity until the first update. The statistics are buffers, saved with the model.

    :param size: the input's (flattened) size.
    :param clip: bound of the normalised values (5, the original HER's).
    :param eps: least standard deviation (0.01, the original HER's).
    """

    count: th.Tensor
    mean: th.Tensor
    sum_of_squares: th.Tensor

    def __init__(self, size: int, clip: float = 5.0, eps: float = 1e-2):
        super().__init__()
        self.clip, self.eps = float(clip), float(eps)
        self.register_buffer("count", th.zeros((), dtype=th.float64))
        self.register_buffer("mean", th.zeros(size, dtype=th.float64))
        self.register_buffer("sum_of_squares", th.zeros(size, dtype=th.float64))  # of the deviations from the mean

    @th.no_grad()
    def update(self, rows: th.Tensor) -> None:
        """Merge the statistics of ``rows`` (batch, size) into the running ones (Chan et al.'s parallel update)."""
        rows = rows.flatten(1).to(th.float64)
        n, batch_mean = len(rows), rows.mean(dim=0)
        batch_squares = (rows - batch_mean).square().sum(dim=0)
        total = self.count + n
        delta = batch_mean - self.mean
        self.sum_of_squares += batch_squares + delta.square() * self.count * n / total
        self.mean += delta * n / total
        self.count.copy_(total)

    def forward(self, x: th.Tensor) -> th.Tensor:
        if self.count == 0:
            return x
        std = (self.sum_of_squares / self.count).sqrt().clamp(min=self.eps)
        normalised = (x.flatten(1) - self.mean.to(x.dtype)) / std.to(x.dtype)
        return normalised.clamp(-self.clip, self.clip).view_as(x)
