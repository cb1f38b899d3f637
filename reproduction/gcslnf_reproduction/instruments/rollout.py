"""Episodes of a policy, step by step (``play_episodes``), and the final distances of a scripted (or the random)
policy (``run_episodes``), for the levels every learning curve is read against and for the probes."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np

from sb3_gcslnf.envs.registry import ScriptedPolicy


class Step(NamedTuple):
    """One step of an episode: what the policy saw, what it did, and what the env answered."""

    observation: dict[str, np.ndarray]
    action: Any
    next_observation: dict[str, np.ndarray]
    reward: float
    terminated: bool
    truncated: bool
    info: dict[str, Any]


def greedy(model: Any) -> ScriptedPolicy:
    """A trained model's deterministic action as a policy of ``play_episodes``."""
    return lambda env, observation: model.predict(observation, deterministic=True)[0]


def play_episodes(
    env_id: str, policy: ScriptedPolicy | None, episodes: int | None, seed: int, action_seed: int | None = None, **env_kwargs
) -> Iterator[list[Step]]:
    """The steps of each of ``episodes`` episodes (None: without end) of ``policy`` (``policy(env.unwrapped, obs)``;
    None: uniform random actions), from reset seeds ``seed``, ``seed + 1``, ...

    :param action_seed: the seed of the random actions (None: ``seed``).
    :param env_kwargs: the env's keyword arguments (a reading).
    """
    env = gym.make(env_id, **env_kwargs)
    env.action_space.seed(seed if action_seed is None else action_seed)
    episode = 0
    while episodes is None or episode < episodes:
        observation = {key: np.array(value) for key, value in env.reset(seed=seed + episode)[0].items()}
        steps: list[Step] = []
        while not steps or not (steps[-1].terminated or steps[-1].truncated):
            action = env.action_space.sample() if policy is None else policy(env.unwrapped, observation)
            following, reward, terminated, truncated, info = env.step(action)
            following = {key: np.array(value) for key, value in following.items()}  # a copy the env cannot change
            steps.append(Step(observation, action, following, float(reward), terminated, truncated, info))
            observation = following
        yield steps
        episode += 1
    env.close()


def run_episodes(env_id: str, policy: ScriptedPolicy | None, episodes: int, seed: int, **env_kwargs) -> dict[str, np.ndarray]:
    """Final-step distances (``distance`` and every ``*_distance`` info key) of each of ``episodes`` episodes of
    ``policy`` (``play_episodes``).

    :param env_kwargs: the env's keyword arguments (a reading).
    """
    finals: dict[str, list[float]] = {}
    for steps in play_episodes(env_id, policy, episodes, seed, **env_kwargs):
        for key, value in steps[-1].info.items():
            if key == "distance" or key.endswith("_distance"):
                finals.setdefault(key, []).append(value)
    return {key: np.array(values) for key, values in finals.items()}
