"""Analytic 2D LiDAR: ray casting against axis-aligned rectangles, vectorised in numpy."""

from __future__ import annotations

import numpy as np

_TINY = 1e-12  # stands in for a zero direction component, so no 0 * inf appears


def _slab_times(origin: np.ndarray, directions: np.ndarray, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit ray parameters of every (ray, box) pair, each of shape (rays, boxes).

    ``boxes`` holds rows ``(x_min, y_min, x_max, y_max)``; ``directions`` unit rows ``(dx, dy)``.
    """
    safe = np.where(np.abs(directions) < _TINY, np.where(directions < 0, -_TINY, _TINY), directions)
    inverse = 1.0 / safe[:, None, :]  # (rays, 1, 2)
    t_low = (boxes[None, :, :2] - origin) * inverse
    t_high = (boxes[None, :, 2:] - origin) * inverse
    entry = np.minimum(t_low, t_high).max(axis=-1)
    exit_ = np.maximum(t_low, t_high).min(axis=-1)
    return entry, exit_


def cast_rays(origin, angles, obstacles: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Distance from ``origin`` along each angle to the first obstacle or to the map border.

    :param origin: (2,) ray origin, inside ``bounds`` and outside every obstacle.
    :param angles: (rays,) absolute ray angles in radians (0 = +x, counter-clockwise).
    :param obstacles: (n, 4) rectangles ``(x_min, y_min, x_max, y_max)``; n may be 0.
    :param bounds: (4,) the map rectangle; rays leave it through its border.
    """
    origin = np.asarray(origin, dtype=float)
    angles = np.atleast_1d(np.asarray(angles, dtype=float))
    directions = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    _, border_exit = _slab_times(origin, directions, np.asarray(bounds, dtype=float)[None])
    distance = border_exit[:, 0]
    obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 4)
    if len(obstacles):
        entry, exit_ = _slab_times(origin, directions, obstacles)
        hit = (entry <= exit_) & (entry >= 0.0)
        distance = np.minimum(distance, np.where(hit, entry, np.inf).min(axis=1))
    return distance


def uncovered_area(obstacles: np.ndarray, bounds: np.ndarray) -> float:
    """Area of the map rectangle ``bounds`` that no obstacle covers, exactly: the map cut at every obstacle edge
    into cells that each lie wholly inside or wholly outside every obstacle."""
    obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 4)
    x0, y0, x1, y1 = np.asarray(bounds, dtype=float)
    xs = np.unique(np.clip(np.concatenate([[x0, x1], obstacles[:, 0], obstacles[:, 2]]), x0, x1))
    ys = np.unique(np.clip(np.concatenate([[y0, y1], obstacles[:, 1], obstacles[:, 3]]), y0, y1))
    cx, cy = (xs[:-1] + xs[1:]) / 2, (ys[:-1] + ys[1:]) / 2  # cell centres
    covered = np.zeros((len(cx), len(cy)), dtype=bool)
    for low_x, low_y, high_x, high_y in obstacles:
        covered |= ((cx >= low_x) & (cx <= high_x))[:, None] & ((cy >= low_y) & (cy <= high_y))[None, :]
    return float(np.sum(np.outer(np.diff(xs), np.diff(ys))[~covered]))


# (x_min, y_min, x_max, y_max) in map units.
DEFAULT_OBSTACLES = (
    (30.0, 30.0, 70.0, 60.0),
    (110.0, 20.0, 140.0, 80.0),
    (20.0, 110.0, 60.0, 170.0),
    (90.0, 110.0, 170.0, 135.0),
    (145.0, 165.0, 175.0, 200.0),
)


def wrapped_angle_difference(a: float, b: float) -> float:
    """|a - b| wrapped to [0, pi]."""
    return float(np.abs((a - b + np.pi) % (2 * np.pi) - np.pi))
