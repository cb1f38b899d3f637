"""Actions outside an env's action space are refused with an error that names the env and the action."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

BOUND_TOLERANCE = 1e-6  # float32 rounding of actions rescaled to the bounds


def checked_action(action_space: spaces.Space, action: Any, env_name: str) -> Any:
    """``action`` as the env uses it (an int for Discrete, a float array clipped to the bounds for Box),
    or a ValueError when it lies outside ``action_space``: non-integers, out-of-range, NaN or misshapen actions."""
    if isinstance(action_space, spaces.Discrete):
        value = np.asarray(action)
        if value.size == 1 and value.ndim <= 1 and np.issubdtype(value.dtype, np.integer):
            index = int(value.reshape(()))
            if action_space.start <= index < action_space.start + action_space.n:
                return index
        raise ValueError(
            f"{env_name}: action must be an integer in [{action_space.start}, {action_space.start + action_space.n}), "
            f"got {action!r}"
        )
    if isinstance(action_space, spaces.Box):
        try:
            value = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{env_name}: action must be numbers of shape {action_space.shape}, got {action!r}") from None
        if value.shape != action_space.shape:
            raise ValueError(f"{env_name}: action must have shape {action_space.shape}, got {action!r}")
        inside = (value >= action_space.low - BOUND_TOLERANCE) & (value <= action_space.high + BOUND_TOLERANCE)
        if not np.all(inside):  # NaN fails both comparisons
            raise ValueError(
                f"{env_name}: action must be finite and within [{action_space.low}, {action_space.high}], got {action!r}"
            )
        return np.clip(value, action_space.low, action_space.high)
    raise TypeError(f"{env_name}: no action check for {action_space}")
