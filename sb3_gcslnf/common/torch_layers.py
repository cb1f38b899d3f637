"""Network helpers shared by every policy and distance: the paper's MLP, optimizer defaults, one update step."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import torch as th
from stable_baselines3.common.torch_layers import create_mlp
from torch import nn

DEFAULT_NET_ARCH = [400, 300]  # paper appendix B

# An optimizer class called as ``optimizer_class(params, lr=..., **kwargs)``: the base class's type does not declare lr
OptimizerFactory = Callable[..., th.optim.Optimizer]


def mlp(
    input_dim: int,
    output_dim: int,
    net_arch: list[int] | None = None,
    activation_fn: type[nn.Module] = nn.SiLU,
    squash: bool = False,
) -> nn.Sequential:
    """Fully connected network with ``net_arch`` hidden layers (None: the paper's [400, 300]), SiLU by default;
    ``squash`` ends it with tanh."""
    hidden = list(DEFAULT_NET_ARCH if net_arch is None else net_arch)
    return nn.Sequential(*create_mlp(input_dim, output_dim, hidden, activation_fn, squash_output=squash))


def default_optimizer_kwargs(optimizer_class: type[th.optim.Optimizer], kwargs: dict[str, Any] | None) -> dict[str, Any]:
    """Adam runs fused (the same update in one kernel, about 0.3 ms less per step on a CPU) unless told otherwise."""
    if kwargs is None and optimizer_class is th.optim.Adam:
        return {"fused": True}
    return dict(kwargs or {})


def minimise(loss: th.Tensor, optimizers: list[th.optim.Optimizer]) -> None:
    """One step of each of ``optimizers`` on ``loss`` (their parameters are disjoint)."""
    for optimizer in optimizers:
        optimizer.zero_grad(set_to_none=True)
    loss.backward()
    for optimizer in optimizers:
        optimizer.step()


def concat_state_goal(observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
    """The networks' input concat(s, g), each flattened per row."""
    return th.cat([observation.flatten(1).float(), goal.flatten(1).float()], dim=1)
