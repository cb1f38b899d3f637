"""The no-learning levels of each table row: the final distances of an agent that never moves (stay) and of a
uniform random policy, measured as the grid measures a run (``evaluation.evaluate``: the row's final episodes, from
its reset seeds). A figure is read against them: a cell within 5% of its stay level, or farther, learned nothing.

``reproduction/benchmarks/levels.py`` measures them into ``levels.json`` (shipped with the package), which the report
reads."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from gcslnf_reproduction.evaluation import evaluate
from gcslnf_reproduction.spec import FINAL_SEED
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.envs import lidar_nav, point_mass

LEVELS = Path(__file__).with_name("levels.json")
NOT_LEARNED = 0.95  # a final distance above 95% of the stay level learned nothing
# the Discrete envs' action that leaves the agent where it is (the Box envs': zero on every axis)
STAY_ACTIONS = {
    "sb3_gcslnf/PointMass-v0": point_mass.STAY,
    "sb3_gcslnf/PointMassObstacle-v0": point_mass.STAY,
    "sb3_gcslnf/FourRoom-v0": point_mass.STAY,
    "sb3_gcslnf/LidarNav-v0": lidar_nav.STAY,
    "sb3_gcslnf/Pusher-v0": point_mass.STAY,  # the end effector makes the point mass's moves
}


class FixedPolicy:
    """Takes one action on every env of a batch: what ``evaluate`` needs of a model (``predict``)."""

    def __init__(self, action: Any):
        self.action = np.asarray(action)

    def predict(self, observation: dict[str, np.ndarray], deterministic: bool = True) -> tuple[np.ndarray, None]:
        return np.stack([self.action] * len(observation["observation"])), None


class RandomPolicy:
    """Uniform random actions from the env's action space, seeded."""

    def __init__(self, action_space: gym.Space, seed: int):
        self.action_space = action_space
        self.action_space.seed(seed)

    def predict(self, observation: dict[str, np.ndarray], deterministic: bool = True) -> tuple[np.ndarray, None]:
        return np.stack([self.action_space.sample() for _ in observation["observation"]]), None


def stay_policy(env_id: str, action_space: gym.Space) -> FixedPolicy:
    if isinstance(action_space, gym.spaces.Box):
        return FixedPolicy(np.zeros(action_space.shape, dtype=action_space.dtype))
    if env_id not in STAY_ACTIONS:
        raise ValueError(f"{env_id}: no stay action is known for its {action_space}; add it to STAY_ACTIONS")
    return FixedPolicy(STAY_ACTIONS[env_id])


def measure(row_name: str, env_kwargs: dict[str, Any] | None = None) -> dict[str, dict[str, float]]:
    """ "stay" and "random" -> the row's metric -> the mean final value over the row's final episodes."""
    row = ROWS[row_name]
    action_space = gym.make(row.env_id, **(env_kwargs or {})).action_space
    policies = {"stay": stay_policy(row.env_id, action_space), "random": RandomPolicy(action_space, FINAL_SEED)}
    levels = {}
    for kind, policy in policies.items():
        final = evaluate(policy, row.env_id, row.final_episodes, FINAL_SEED, env_kwargs)  # type: ignore[arg-type]
        levels[kind] = {metric: final[metric] for metric in row.metrics}
    return levels


def load_levels(path: Path = LEVELS) -> dict[str, dict[str, dict[str, float]]]:
    """row -> "stay" / "random" -> metric -> level, as measured (rows not measured yet are absent)."""
    return json.loads(path.read_text())["levels"] if path.exists() else {}


def not_learned(value: float, stay: float | None) -> bool:
    """Whether a final distance sits within 5% of the stay level, or farther than it."""
    return stay is not None and value >= NOT_LEARNED * stay
