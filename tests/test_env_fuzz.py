"""Fuzzing: every registered env under random seeds and random valid actions, and the goal checks under
random malformed observation spaces."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sb3_gcslnf.common.goal_env_checks import check_observation_space
from sb3_gcslnf.envs import CORE_ENVIRONMENTS, ENVIRONMENTS

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")
fuzz_settings = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def rollout(env_id: str, seed: int, steps: int) -> tuple[gym.Env, list[dict], list[dict]]:
    env = gym.make(env_id)
    env.action_space.seed(seed)
    observation, info = env.reset(seed=seed)
    observations, infos = [observation], [info]
    for _ in range(steps):
        observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert np.isfinite(reward)
        observations.append(observation)
        infos.append(info)
        if terminated or truncated:
            break
    return env, observations, infos


def check_rollout(env_id: str, seed: int, steps: int) -> None:
    try:
        env, observations, infos = rollout(env_id, seed, steps)
    except ImportError as error:
        pytest.skip(f"{env_id}: {error}")
    for observation in observations:
        assert all(np.all(np.isfinite(observation[key])) for key in GOAL_KEYS)
        assert env.observation_space.contains(observation), observation
    expected_keys = {"is_success", "distance", *ENVIRONMENTS[env_id].table_metrics}
    assert all(expected_keys <= set(info) for info in infos)
    achieved = np.stack([o["achieved_goal"] for o in observations])
    desired = np.stack([o["desired_goal"] for o in observations[::-1]])  # pairs from different steps
    unwrapped = env.unwrapped
    batched = unwrapped.compute_reward(achieved, desired, [{}] * len(achieved))
    one_by_one = [unwrapped.compute_reward(a, d, {}) for a, d in zip(achieved, desired, strict=True)]
    np.testing.assert_allclose(batched, np.asarray(one_by_one, dtype=np.float64).reshape(batched.shape), rtol=1e-6)


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
@fuzz_settings
@given(seed=st.integers(0, 2**31 - 1), steps=st.integers(1, 120))
def test_random_rollouts_stay_finite_in_their_spaces_with_batched_rewards(env_id, seed, steps):
    check_rollout(env_id, seed, steps)


@pytest.mark.parametrize("env_id", [env_id for env_id in ENVIRONMENTS if env_id not in CORE_ENVIRONMENTS])
@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), steps=st.integers(1, 50))
def test_random_rollouts_of_the_extra_envs(env_id, seed, steps):
    check_rollout(env_id, seed, steps)


boxes = st.builds(
    lambda shape: spaces.Box(-1.0, 1.0, shape=shape, dtype=np.float32),
    st.lists(st.integers(1, 3), min_size=1, max_size=3).map(tuple),
)
entries = st.one_of(boxes, st.builds(spaces.Discrete, st.integers(1, 4)))
key_sets = st.dictionaries(st.sampled_from([*GOAL_KEYS, "extra"]), entries, max_size=4)


def is_valid(space: spaces.Space) -> bool:
    """The goal checks' contract, written independently: a Dict with three Box goal keys, achieved and desired
    goals of one shape."""
    if not isinstance(space, spaces.Dict) or not all(key in space.spaces for key in GOAL_KEYS):
        return False
    if not all(isinstance(space[key], spaces.Box) for key in GOAL_KEYS):
        return False
    return space["achieved_goal"].shape == space["desired_goal"].shape


@settings(max_examples=200, deadline=None)
@given(st.one_of(key_sets.map(spaces.Dict), boxes))
def test_goal_checks_accept_exactly_the_valid_spaces_and_name_the_problem_otherwise(space):
    if is_valid(space):
        check_observation_space(space)
    else:
        with pytest.raises(ValueError, match=r"goal env|goal key|must be a Box|same shape"):
            check_observation_space(space)
