"""Contracts every registered core environment keeps: spaces, checkers, rewards, seeding, rendering."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gymnasium_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import CORE_ENVIRONMENTS, ENVIRONMENTS


def rollout(env: gym.Env, seed: int, n_steps: int):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, actions = [obs], []
    for _ in range(n_steps):
        action = env.action_space.sample()
        obs, *_ = env.step(action)
        observations.append(obs)
        actions.append(action)
    return observations, actions


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_both_env_checkers_pass(env_id):
    env = gym.make(env_id, render_mode="rgb_array").unwrapped
    gymnasium_check_env(env, skip_render_check=False)
    sb3_check_env(env, warn=True)


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_dict_spaces_are_float32_and_contain_observations(env_id):
    env = gym.make(env_id)
    assert set(env.observation_space.spaces) == {"observation", "achieved_goal", "desired_goal"}
    for observation in rollout(env, seed=0, n_steps=30)[0]:
        for key, value in observation.items():
            assert value.dtype == np.float32
            assert env.observation_space[key].contains(value), key


@pytest.mark.parametrize("reward_type", ["sparse", "l2", "inverse_l2"])
@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_batched_compute_reward_equals_per_sample_calls(env_id, reward_type):
    env = gym.make(env_id, reward_type=reward_type)
    observations, _ = rollout(env, seed=1, n_steps=40)
    achieved = np.stack([obs["achieved_goal"] for obs in observations])
    desired = np.stack([obs["desired_goal"] for obs in observations])
    desired[::3] = achieved[::3]  # some successes, so the sparse reward takes both values
    batched = env.unwrapped.compute_reward(achieved, desired, None)
    single = [env.unwrapped.compute_reward(a, d, None) for a, d in zip(achieved, desired, strict=True)]
    assert batched.shape == (len(achieved),)
    np.testing.assert_allclose(batched, single, rtol=1e-6)
    if reward_type == "sparse":
        assert set(np.unique(batched)) == {-1.0, 0.0}


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_step_reward_and_info_match_the_goals(env_id):
    env = gym.make(env_id)
    env.reset(seed=2)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    distance = np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"])
    assert info["distance"] == pytest.approx(distance, rel=1e-5)
    assert reward == env.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
    assert info["is_success"] == float(distance < env.unwrapped.distance_threshold)
    assert not terminated and not truncated


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_seeded_resets_and_rollouts_reproduce_exactly(env_id):
    first, _ = rollout(gym.make(env_id), seed=7, n_steps=25)
    second, _ = rollout(gym.make(env_id), seed=7, n_steps=25)
    other, _ = rollout(gym.make(env_id), seed=8, n_steps=0)
    for a, b in zip(first, second, strict=True):
        for key in a:
            np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(first[0]["desired_goal"], other[0]["desired_goal"])


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_time_limit_truncates_at_the_horizon(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    horizon = ENVIRONMENTS[env_id].max_episode_steps
    for step in range(1, horizon + 1):
        *_, terminated, truncated, _ = env.step(env.action_space.sample())
        assert truncated == (step == horizon) and not terminated


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_render_draws_agent_and_goal(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=3)
    image = env.render()
    assert image.shape == (256, 256, 3) and image.dtype == np.uint8
    red = np.all(image == (220, 30, 30), axis=-1)
    green = np.all(image == (20, 170, 60), axis=-1)
    assert red.sum() > 10 and green.sum() > 10
    no_render = gym.make(env_id)
    no_render.reset(seed=3)
    assert no_render.render() is None
