"""Heatmaps over a 2-D map of a function of goals: a learned distance p(x, x_ref) for every free position x (paper
figures 8, 10), or a reward r(x, x_ref).

Works for any model with a distance (``model.distance``, e.g. GCSL-NF with any of ``sb3_gcslnf.DISTANCES``)
on any env that says how positions map to goals (``goal_at``), where it may stand (``is_free``) and how
large its map is (``map_extent``): point mass, obstacle, four-room and LiDAR (at a fixed heading, through
the env's scan).

    from gcslnf_reproduction.instruments.heatmaps import plot_proximity_map
    plot_proximity_map(model, gym.make("sb3_gcslnf/FourRoom-v0").unwrapped, reference=(-0.6, -0.6))
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th

#: values(goals, references) -> one value per row, for (n, goal_dim) arrays
GoalValues = Callable[[np.ndarray, np.ndarray], np.ndarray]


def goal_map(values: GoalValues, env: Any, reference: Any, resolution: int = 80, **goal_kwargs: Any) -> np.ndarray:
    """``values(goal at x, goal at reference)`` on a ``resolution`` x ``resolution`` grid over the map, row 0 at
    the top (as ``imshow`` draws it), NaN where the env is not free. ``goal_kwargs`` go to ``env.goal_at``
    (LiDAR: ``heading_index``)."""
    low, high = env.map_extent
    centres = low + (np.arange(resolution) + 0.5) * (high - low) / resolution
    xs, ys = np.meshgrid(centres, centres[::-1])
    positions = np.stack([xs.ravel(), ys.ravel()], axis=1)
    goals = np.stack([env.goal_at(position, **goal_kwargs) for position in positions]).astype(np.float32)
    reference_goal = env.goal_at(np.asarray(reference, float), **goal_kwargs).astype(np.float32)
    found = np.asarray(values(goals, np.repeat(reference_goal[None], len(goals), axis=0))).reshape(resolution, resolution)
    free = np.array([env.is_free(position) for position in positions]).reshape(resolution, resolution)
    return np.where(free, found, np.nan)


def proximity_map(model: Any, env: Any, reference: Any, resolution: int = 80, **goal_kwargs: Any) -> np.ndarray:
    """``goal_map`` of p(x, x_ref) by ``model.distance``."""

    def proximity(goals: np.ndarray, references: np.ndarray) -> np.ndarray:
        with th.no_grad():
            x, x_ref = (th.as_tensor(array, device=model.device) for array in (goals, references))
            return model.distance.proximity(x, x_ref).cpu().numpy()

    return goal_map(proximity, env, reference, resolution, **goal_kwargs)


def plot_goal_map(
    image: np.ndarray,
    env: Any,
    reference: Any,
    ax: Any = None,
    label: str = "p(x, x_ref)",
    limits: tuple[float, float] = (0, 1),
) -> Any:
    """Draw a ``goal_map`` (blocked places blank, the reference marked by a star) on ``ax`` (a new figure by
    default), its colours spanning ``limits``; returns the axes."""
    from matplotlib import pyplot as plt

    ax = plt.subplots(figsize=(4, 4))[1] if ax is None else ax
    low, high = env.map_extent
    drawn = ax.imshow(image, extent=(low, high, low, high), vmin=limits[0], vmax=limits[1], cmap="viridis")
    ax.plot(*reference, marker="*", markersize=14, color="red", markeredgecolor="white")
    ax.figure.colorbar(drawn, ax=ax, fraction=0.046, label=label)
    return ax


def plot_proximity_map(model: Any, env: Any, reference: Any, ax: Any = None, resolution: int = 80, **goal_kwargs: Any) -> Any:
    """Draw ``proximity_map`` on ``ax`` (``plot_goal_map``); returns the axes."""
    return plot_goal_map(proximity_map(model, env, reference, resolution, **goal_kwargs), env, reference, ax)
