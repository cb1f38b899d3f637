"""Checks shared by the baselines' tests: SB3 conventions that every algorithm must keep."""

from __future__ import annotations

import csv
from collections.abc import Callable

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.logger import configure

POINT_MASS = "sb3_gcslnf/PointMass-v0"
SMALL = dict(batch_size=32, policy_kwargs=dict(net_arch=[32, 32]))


def parameters(model: BaseAlgorithm) -> list[np.ndarray]:
    return [p.detach().cpu().numpy().copy() for p in model.policy.state_dict().values()]


def observations(n: int = 16, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    goals = rng.uniform(-1, 1, size=(2, n, 2)).astype(np.float32)
    return {"observation": goals[0], "achieved_goal": goals[0], "desired_goal": goals[1]}


def action_scores(model: BaseAlgorithm, obs: dict[str, np.ndarray]) -> np.ndarray:
    with th.no_grad():
        return model.policy.action_scores({k: th.as_tensor(v) for k, v in obs.items()}).numpy()


def assert_save_load_round_trip(model: BaseAlgorithm, path, with_env: bool, env_id: str = POINT_MASS) -> BaseAlgorithm:
    """Parameters, optimizer states and greedy predictions survive save/load, with or without an env."""
    model.save(path)
    loaded = type(model).load(path, env=gym.make(env_id) if with_env else None)
    for a, b in zip(parameters(model), parameters(loaded), strict=True):
        np.testing.assert_array_equal(a, b)
    for name in model.policy.optimizer_names:
        saved, restored = (getattr(m.policy, name).state_dict()["state"] for m in (model, loaded))
        assert saved.keys() == restored.keys() and len(saved) > 0
        for key in saved:
            th.testing.assert_close(saved[key]["exp_avg"], restored[key]["exp_avg"])
    obs = observations()
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert loaded.learning_starts == model.learning_starts
    return loaded


def assert_same_seed_same_parameters(make: Callable[[int], BaseAlgorithm], steps: int) -> None:
    first, second, other = make(3).learn(steps), make(3).learn(steps), make(4).learn(steps)
    for a, b in zip(parameters(first), parameters(second), strict=True):
        np.testing.assert_array_equal(a, b)
    assert any(not np.array_equal(a, b) for a, b in zip(parameters(first), parameters(other)))


def last_logged_row(model: BaseAlgorithm, steps: int, tmp_path) -> dict[str, float]:
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(steps, log_interval=1)
    with open(tmp_path / "progress.csv") as handle:
        rows = list(csv.DictReader(handle))
    return {key: float(value) for key, value in rows[-1].items() if value != ""}
