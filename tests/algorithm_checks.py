"""Helpers shared by the algorithm tests: small models of every registered algorithm, test observations, logs."""

from __future__ import annotations

import copy
import csv

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.logger import configure

from sb3_gcslnf import ALGORITHMS, GCSL
from tests.goal_envs import ContinuousPointEnv

POINT_MASS = "sb3_gcslnf/PointMass-v0"
CONTINUOUS_HORIZON = 20  # ContinuousPointEnv's; it has no TimeLimit spec
SMALL = dict(batch_size=32, policy_kwargs=dict(net_arch=[32, 32]))
# What each algorithm needs beyond SMALL to train within a few hundred steps of a small test env.
SMALL_EXTRA = {
    "gcslnf": dict(distance_kwargs=dict(net_arch=[32, 32])),
    "gcsl": dict(random_episodes=2),
    "wgcsl": dict(random_episodes=2),
    "crl": dict(policy_kwargs=dict(net_arch=[32, 32], representation_dim=8)),
    # rl-zoo3's buffers (5e4, 1e6) would make every saved buffer large; learning starts after 2 episodes (100 steps);
    # SB3 collects whole train_freq rollouts, so the tests' step counts (120 + 130) need a train_freq that divides them
    "her_dqn_tuned": dict(buffer_size=10_000, learning_starts=100, train_freq=2),
    "her_tqc": dict(buffer_size=10_000, learning_starts=100),
    "her_ddpg": dict(learning_starts=2 * CONTINUOUS_HORIZON),  # 2 episodes, not the default's 20 random ones
    "her_dqn_learned": dict(replay_buffer_kwargs=dict(distance_kwargs=dict(net_arch=[32, 32]))),
    "her_ddpg_learned": dict(
        learning_starts=2 * CONTINUOUS_HORIZON, replay_buffer_kwargs=dict(distance_kwargs=dict(net_arch=[32, 32]))
    ),
}
NEEDS_EPISODE_LENGTH = (
    "gcsl",
    "her_ddpg",
    "her_tqc",
    "her_ddpg_learned",
)  # on ContinuousPointEnv, which has no TimeLimit spec
# (algorithm, action space kind) for every registered algorithm and every kind it supports
CASES = [
    (name, kind)
    for name, entry in ALGORITHMS.items()
    for kind, space in (("discrete", spaces.Discrete), ("box", spaces.Box))
    if space in entry.action_spaces
]


def make_env(name: str, kind: str) -> gym.Env:
    """Point mass (Discrete) or a continuous point (Box, actions in [-2, 2]), with the reward the algorithm needs."""
    if kind == "discrete":
        return gym.make(POINT_MASS, **ALGORITHMS[name].env_kwargs)
    return ContinuousPointEnv(horizon=CONTINUOUS_HORIZON, action_scale=2.0)


def small_model(name: str, kind: str = "discrete", env=None, seed: int = 0, **kwargs) -> BaseAlgorithm:
    """A registered algorithm with small networks and batches, on ``env`` (default: ``make_env``)."""
    settings = copy.deepcopy({**SMALL, **SMALL_EXTRA.get(name, {}), **kwargs})  # SB3 edits policy_kwargs in place
    if kind == "box" and name in NEEDS_EPISODE_LENGTH:
        settings.setdefault("episode_length", CONTINUOUS_HORIZON)
    return ALGORITHMS[name].make(make_env(name, kind) if env is None else env, seed=seed, **settings)


def parameters(model: BaseAlgorithm) -> list[np.ndarray]:
    """Every tensor the model saves (networks, distance, target networks), as numpy arrays."""
    arrays = []
    for state_dict in model.get_parameters().values():
        if "state" not in state_dict:  # a module's state dict; optimizer states are compared separately
            arrays += [tensor.detach().cpu().numpy().copy() for tensor in state_dict.values()]
    return arrays


def observations(n: int = 16, seed: int = 1, dim: int = 2) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    goals = rng.uniform(-1, 1, size=(2, n, dim)).astype(np.float32)
    return {"observation": goals[0], "achieved_goal": goals[0], "desired_goal": goals[1]}


def action_scores(model: BaseAlgorithm, obs: dict[str, np.ndarray]) -> np.ndarray:
    with th.no_grad():
        return model.policy.action_scores({k: th.as_tensor(v) for k, v in obs.items()}).numpy()


def last_logged_row(model: BaseAlgorithm, steps: int, tmp_path) -> dict[str, float]:
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(steps, log_interval=1)
    with open(tmp_path / "progress.csv") as handle:
        rows = list(csv.DictReader(handle))
    return {key: float(value) for key, value in rows[-1].items() if value != ""}


class ToyGCSL(GCSL):
    """A new algorithm as a user would add one (here: GCSL with another name and default batch size).

    :param batch_size: hindsight tuples per gradient step (64 here).
    :param kwargs: as ``GCSL``.
    """

    def __init__(self, policy, env, batch_size: int = 64, **kwargs):
        super().__init__(policy, env, batch_size=batch_size, **kwargs)
