"""Episodes of a scripted (or the random) policy, for the levels every learning curve is read against."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from sb3_gcslnf.envs.registry import ScriptedPolicy


def run_episodes(env_id: str, policy: ScriptedPolicy | None, episodes: int, seed: int, **env_kwargs) -> dict[str, np.ndarray]:
    """Final-step distances (``distance`` and every ``*_distance`` info key) of each of ``episodes`` episodes of
    ``policy`` (``policy(env.unwrapped, obs)``; None: uniform random actions), reset seeds ``seed``, ``seed + 1``, ...

    :param env_kwargs: the env's keyword arguments (a reading).
    """
    env = gym.make(env_id, **env_kwargs)
    env.action_space.seed(seed)
    finals: dict[str, list[float]] = {}
    for episode in range(episodes):
        obs, info = env.reset(seed=seed + episode)
        done = False
        while not done:
            action = env.action_space.sample() if policy is None else policy(env.unwrapped, obs)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        for key, value in info.items():
            if key == "distance" or key.endswith("_distance"):
                finals.setdefault(key, []).append(value)
    env.close()
    return {key: np.array(values) for key, values in finals.items()}
