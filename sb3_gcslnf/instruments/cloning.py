"""A classifier of the discrete action from given inputs, with the paper's network: the behaviour-cloning and
inverse-dynamics probes of the LiDAR calibration."""

from __future__ import annotations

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
