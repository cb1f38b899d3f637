"""The grid's evaluations: greedy episodes from fixed reset seeds, the same for every run of a row."""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf.common.evaluation import as_trained, evaluate_final_distance


def evaluate(
    model: BaseAlgorithm, env_id: str, episodes: int, seed: int, env_kwargs: dict[str, Any] | None = None
) -> dict[str, float]:
    """Mean final ``distance``, every ``*_distance`` and the success rate over ``episodes`` greedy episodes (the
    observations normalised as the model trained, where it trains through ``VecNormalize``)."""
    env = as_trained(model, make_vec_env(env_id, n_envs=1, seed=seed, env_kwargs=env_kwargs))  # seeds the resets too
    try:
        finals = evaluate_final_distance(model, env, n_episodes=episodes)
    finally:
        env.close()
    return {key: float(np.mean(values)) for key, values in finals.items()}
