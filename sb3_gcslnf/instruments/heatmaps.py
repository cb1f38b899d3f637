"""Heatmaps of a learned distance over a 2-D map: p(x, x_ref) for every free position x (paper figures 8, 10).

Works for any model with a distance (``model.distance``, e.g. GCSL-NF with any of ``sb3_gcslnf.DISTANCES``)
on any env that says how positions map to goals (``goal_at``), where it may stand (``is_free``) and how
large its map is (``map_extent``): point mass, obstacle, four-room and LiDAR (at a fixed heading, through
the env's scan).

    from sb3_gcslnf.instruments.heatmaps import plot_proximity_map
    plot_proximity_map(model, gym.make("sb3_gcslnf/FourRoom-v0").unwrapped, reference=(-0.6, -0.6))
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th


def proximity_map(model: Any, env: Any, reference: Any, resolution: int = 80, **goal_kwargs: Any) -> np.ndarray:
    """p(goal at x, goal at ``reference``) on a ``resolution`` x ``resolution`` grid over the map, row 0 at the
    top (as ``imshow`` draws it), NaN where the env is not free. ``goal_kwargs`` go to ``env.goal_at``
    (LiDAR: ``heading_index``)."""
    low, high = env.map_extent
    centres = low + (np.arange(resolution) + 0.5) * (high - low) / resolution
    xs, ys = np.meshgrid(centres, centres[::-1])
    positions = np.stack([xs.ravel(), ys.ravel()], axis=1)
    goals = np.stack([env.goal_at(position, **goal_kwargs) for position in positions]).astype(np.float32)
    reference_goal = env.goal_at(np.asarray(reference, float), **goal_kwargs).astype(np.float32)
    references = np.repeat(reference_goal[None], len(goals), axis=0)
    with th.no_grad():
        values = model.distance.proximity(
            th.as_tensor(goals, device=model.device), th.as_tensor(references, device=model.device)
        )
    values = values.cpu().numpy().reshape(resolution, resolution)
    free = np.array([env.is_free(position) for position in positions]).reshape(resolution, resolution)
    return np.where(free, values, np.nan)


def plot_proximity_map(model: Any, env: Any, reference: Any, ax: Any = None, resolution: int = 80, **goal_kwargs: Any) -> Any:
    """Draw ``proximity_map`` (blocked places blank, the reference marked by a star) on ``ax`` (a new figure by
    default); returns the axes."""
    from matplotlib import pyplot as plt

    ax = plt.subplots(figsize=(4, 4))[1] if ax is None else ax
    low, high = env.map_extent
    image = ax.imshow(proximity_map(model, env, reference, resolution, **goal_kwargs), extent=(low, high, low, high),
                      vmin=0.0, vmax=1.0, cmap="viridis")  # fmt: skip
    ax.plot(*reference, marker="*", markersize=14, color="red", markeredgecolor="white")
    ax.figure.colorbar(image, ax=ax, fraction=0.046, label="p(x, x_ref)")
    return ax
