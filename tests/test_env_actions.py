"""Every env of the package refuses actions outside its action space, naming the env and the action."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from sb3_gcslnf.envs import ENVIRONMENTS

ENV_IDS = list(ENVIRONMENTS)


def make(env_id: str) -> gym.Env:
    try:
        env = gym.make(env_id)
    except ImportError as error:
        pytest.skip(f"{env_id}: {error}")
    env.reset(seed=0)
    return env


def bad_actions(space: gym.spaces.Space) -> list:
    if isinstance(space, gym.spaces.Discrete):
        return [2.7, 2.0, -1, int(space.n), np.array([1, 2]), "1", None]
    shape = space.shape
    return [
        np.full(shape, np.nan),
        np.full(shape, np.inf),
        np.full(shape, 1.5),
        np.zeros(shape[0] - 1),
        np.zeros((1, *shape)),
    ]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_actions_outside_the_action_space_are_refused(env_id):
    env = make(env_id)
    name = type(env.unwrapped).__name__
    for action in bad_actions(env.action_space):
        with pytest.raises(ValueError, match=rf"{name}: action must"):
            env.step(action)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_actions_sb3_and_gymnasium_pass_are_accepted(env_id):
    env = make(env_id)
    space = env.action_space
    accepted = [space.sample()]
    if isinstance(space, gym.spaces.Discrete):
        accepted += [1, np.int64(1), np.array(1), np.array([1])]  # a python int, numpy scalars, one-element arrays
    else:
        accepted += [space.high.astype(np.float64), space.low.astype(np.float32).tolist()]  # the bounds, any float type
    for action in accepted:
        observation, *_ = env.step(action)
        assert all(np.all(np.isfinite(value)) for value in observation.values())
