"""How well a distance over goals ranks the true one: Spearman's correlation with the shortest path (four-room).

from gcslnf_reproduction.instruments.distance_ranks import rank_correlations
rank_correlations(model.distance, "sb3_gcslnf/FourRoom-v0", seed=1000)  # {"all pairs": ..., "local": ...}
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from scipy.stats import spearmanr

from gcslnf_reproduction.instruments.diagnostics import probe_observations

LOCAL_RADIUS = 0.3  # local pairs: x' within 0.3 of x in each coordinate, 6 moves of 0.05 per axis on four-room


def rank_correlations(distance: Any, env_id: str, seed: int, pairs: int = 512) -> dict[str, float]:
    """Spearman's correlation of 1 - p(x, x') with the env's shortest path (``shortest_path_lengths``) over pairs of
    seeded reset states ("all pairs"), and over pairs whose x' is uniform within ``LOCAL_RADIUS`` of x per
    coordinate ("local"), where a local distance is meant to rank. ``distance.proximity`` takes two tensors."""
    env: Any = gym.make(env_id).unwrapped  # shortest_path_lengths(x, x') of the env's map
    probes = probe_observations(env_id, pairs, seed=seed)
    x = probes["achieved_goal"]
    space = env.observation_space["achieved_goal"]
    offsets = np.random.default_rng(seed).uniform(-LOCAL_RADIUS, LOCAL_RADIUS, x.shape)
    partners = {"all pairs": probes["desired_goal"], "local": np.clip(x + offsets, space.low, space.high).astype(np.float32)}
    numbers = {}
    for name, x_prime in partners.items():
        with th.no_grad():
            proximity = distance.proximity(th.as_tensor(x), th.as_tensor(x_prime)).numpy()
        numbers[name] = float(spearmanr(1 - proximity, env.shortest_path_lengths(x, x_prime)).statistic)
    return numbers
