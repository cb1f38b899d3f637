"""A classifier of the discrete action from given inputs, with the paper's network: the behaviour-cloning and
inverse-dynamics probes of the LiDAR calibration, its predictions, and the greedy policy it makes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F

from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH, mlp


def train_classifier(x: np.ndarray, y: np.ndarray, steps: int, seed: int, actions: int = 5) -> th.nn.Module:
    """The paper's [400, 300] SiLU network trained by cross-entropy to predict ``y`` from ``x``: ``steps`` Adam
    steps (learning rate 1e-3) on batches of 256 rows drawn uniformly with replacement."""
    th.manual_seed(seed)
    net = mlp(x.shape[1], actions, DEFAULT_NET_ARCH, th.nn.SiLU)
    optimizer = th.optim.Adam(net.parameters(), lr=1e-3)
    x_t, y_t = th.as_tensor(x), th.as_tensor(y)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        rows = th.as_tensor(rng.integers(len(x), size=256))
        loss = F.cross_entropy(net(x_t[rows]), y_t[rows])
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    return net


def predicted_actions(net: th.nn.Module, x: np.ndarray) -> np.ndarray:
    """The classifier's action (its largest output) for each row of ``x``."""
    with th.no_grad():
        return net(th.as_tensor(x)).argmax(1).numpy()


def goal_conditioned_policy(net: th.nn.Module) -> Callable[[Any, dict[str, np.ndarray]], int]:
    """The greedy policy ``(env, obs) -> action`` of a classifier of (observation, desired goal)."""

    def policy(env: Any, obs: dict[str, np.ndarray]) -> int:
        return int(predicted_actions(net, np.concatenate([obs["observation"], obs["desired_goal"]])[None])[0])

    return policy
