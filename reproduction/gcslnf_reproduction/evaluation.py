"""The grid's evaluations: greedy episodes from fixed reset seeds, the same for every run of a row."""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf.common.evaluation import as_trained, evaluate_final_distance
from sb3_gcslnf.envs import ENVIRONMENTS


def evaluate(
    model: BaseAlgorithm, env_id: str, episodes: int, seed: int, env_kwargs: dict[str, Any] | None = None
) -> dict[str, float]:
    """Mean final ``distance``, every ``*_distance`` and the success rate over ``episodes`` greedy episodes (the
    observations normalised as the model trained, where it trains through ``VecNormalize``); where the env sorts
    its episodes into kinds (``EnvEntry.episode_kinds``), each kind's share of the episodes and its own means too
    (``"<kind>/share"``, ``"<kind>/distance"``, ...)."""
    key = ENVIRONMENTS[env_id].episode_kind_key
    env = as_trained(model, make_vec_env(env_id, n_envs=1, seed=seed, env_kwargs=env_kwargs))  # seeds the resets too
    try:
        finals = evaluate_final_distance(model, env, n_episodes=episodes, label_key=key)
    finally:
        env.close()
    kinds = finals.pop(key) if key is not None else np.array([])
    means = {name: float(np.mean(values)) for name, values in finals.items()}
    for kind in ENVIRONMENTS[env_id].episode_kinds:
        chosen = np.asarray(kinds == kind)
        means[f"{kind}/share"] = float(np.mean(chosen))
        means.update({f"{kind}/{name}": float(np.mean(values[chosen])) for name, values in finals.items() if chosen.any()})
    return means
