"""Evaluation by the paper's metric: the distances to the goal at the end of each episode."""

from __future__ import annotations

import copy
from collections import defaultdict
from typing import Any, cast

import gymnasium as gym
import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize, unwrap_vec_normalize

from sb3_gcslnf.common.goal_metrics import GoalMetrics


def evaluate_final_distance(
    model: BaseAlgorithm,
    env: gym.Env | VecEnv,
    n_episodes: int = 100,
    deterministic: bool = True,
    seed: int | None = None,
    label_key: str | None = None,
) -> dict[str, np.ndarray]:
    """Run ``n_episodes`` episodes and return each finished episode's final distance and success (``GoalMetrics``),
    as arrays of length ``n_episodes``: the env's own ``*distance`` info keys, else ``distance`` =
    ``||achieved_goal - desired_goal||`` of the final observation; ``is_success`` from ``info["is_success"]``,
    ``info["success"]`` or a sparse ``compute_reward``, where the env has one of them.

    The policy sees the observations as it was trained on them: through the statistics of ``env``'s own
    ``VecNormalize`` where it is wrapped in one (e.g. ``as_trained``'s, rl-zoo3's), else through the model's
    (``model.get_vec_normalize_env()``) where it has one; the statistics are read, never updated, and the metrics
    are computed on the raw observations.

    :param model: the model to evaluate (any SB3 algorithm, or an object with SB3's ``predict``).
    :param env: a goal env, or a VecEnv of them over whose columns the episodes are shared out.
    :param n_episodes: episodes to run, over all columns.
    :param deterministic: passed to ``model.predict`` (True: the greedy action).
    :param seed: reset seed of the first episode (a VecEnv's column i gets ``seed + i``), so that the same model
        meets the same goals at every call; None continues the env's own random stream.
    :param label_key: an ``info`` key that labels each episode (e.g. the obstacle env's ``"route"``); its value at
        each episode's last step is returned too, under that key (an array of strings).
    """
    if isinstance(n_episodes, bool) or not isinstance(n_episodes, int) or n_episodes < 1:
        raise ValueError(f"n_episodes must be an integer >= 1, got {n_episodes!r}")
    if not isinstance(env, VecEnv):
        single_env = env
        env = DummyVecEnv([lambda: single_env])
    env, statistics, metrics = _as_evaluated(model, env)
    if seed is not None:
        env.seed(seed)
    targets = np.array([(n_episodes + i) // env.num_envs for i in range(env.num_envs)])
    counts = np.zeros(env.num_envs, dtype=int)
    finals: dict[str, list[float]] = defaultdict(list)
    labels: list[str] = []
    observation = env.reset()
    while np.any(counts < targets):
        seen = observation if statistics is None else statistics.normalize_obs(observation)  # type: ignore[arg-type]
        action, _ = model.predict(cast(np.ndarray | dict[str, np.ndarray], seen), deterministic=deterministic)
        observation, _, dones, infos = env.step(action)
        for column in np.flatnonzero(dones):
            if counts[column] < targets[column]:
                counts[column] += 1
                for key, value in metrics.final(infos[column], int(column)).items():
                    finals[key].append(value)
                if label_key is not None:
                    labels.append(str(infos[column][label_key]))
    result = {key: np.asarray(values) for key, values in finals.items()}
    if label_key is not None:
        result[label_key] = np.array(labels)
    return result


def _as_evaluated(model: Any, env: VecEnv) -> tuple[VecEnv, VecNormalize | None, GoalMetrics]:
    """The env to step, the statistics to show its observations to the policy through, and its metrics: ``env``'s
    own ``VecNormalize`` is stepped around where it is the outermost wrapper (so that it never updates), undone for
    the metrics where it lies deeper; without one, the model's statistics are used."""
    own = unwrap_vec_normalize(env)
    if isinstance(env, VecNormalize):
        return env.venv, env, GoalMetrics(env.venv)
    if own is not None:
        return env, None, GoalMetrics(env, normalized_by=own)
    trained = model.get_vec_normalize_env() if hasattr(model, "get_vec_normalize_env") else None
    return env, trained, GoalMetrics(env)


def as_trained(model: BaseAlgorithm, env: VecEnv) -> VecEnv:
    """``env`` as ``model`` sees it: through a frozen copy of the model's ``VecNormalize`` observation statistics
    (no updates, rewards unscaled) where it trains through one, else ``env`` itself (also for a policy that is
    not an SB3 model and only predicts)."""
    trained = model.get_vec_normalize_env() if hasattr(model, "get_vec_normalize_env") else None
    if trained is None:
        return env
    frozen = VecNormalize(env, training=False, norm_obs=trained.norm_obs, norm_reward=False, clip_obs=trained.clip_obs,
                          gamma=trained.gamma, epsilon=trained.epsilon, norm_obs_keys=trained.norm_obs_keys)  # fmt: skip
    frozen.obs_rms = copy.deepcopy(trained.obs_rms)
    return frozen
