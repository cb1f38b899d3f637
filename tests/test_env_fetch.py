"""Fetch Reach / Push wrappers (need the `robotics` extra)."""

import builtins

import gymnasium as gym
import numpy as np
import pytest

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import make_fetch_push, make_fetch_reach


def test_a_missing_robotics_package_names_the_extra(monkeypatch):
    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name == "gymnasium_robotics":
            raise ImportError("No module named 'gymnasium_robotics'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)
    with pytest.raises(ImportError, match=r"sb3-gcslnf\[robotics\]"):
        make_fetch_reach()


pytest.importorskip(
    "gymnasium_robotics", reason="the Fetch envs need the `robotics` extra: pip install 'sb3-gcslnf[robotics]'"
)


@pytest.mark.parametrize("env_id, obs_dim", [("sb3_gcslnf/FetchReach-v0", 10), ("sb3_gcslnf/FetchPush-v0", 25)])
def test_fetch_steps_report_the_goal_distance_and_truncate_at_50(env_id, obs_dim):
    env = gym.make(env_id)
    obs, info = env.reset(seed=0)
    assert obs["observation"].shape == (obs_dim,) and obs["desired_goal"].shape == (3,)
    assert info["distance"] == pytest.approx(np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]))
    env.action_space.seed(0)
    achieved, desired = [], []
    for step in range(1, 51):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert info["distance"] == pytest.approx(np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]))
        assert reward == env.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        assert truncated == (step == 50) and not terminated
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
    if env_id.endswith("Push-v0"):
        gripper, block = obs["observation"][:3], obs["observation"][3:6]
        assert info["gripper_object_distance"] == pytest.approx(np.linalg.norm(gripper - block))
    achieved, desired = np.array(achieved), np.array(desired)
    compute_reward = env.get_wrapper_attr("compute_reward")
    batched = compute_reward(achieved, desired, None)
    assert batched.shape == (50,)
    np.testing.assert_array_equal(batched, [compute_reward(a, d, None) for a, d in zip(achieved, desired, strict=True)])


def test_fetch_seeded_resets_reproduce():
    first = gym.make("sb3_gcslnf/FetchPush-v0").reset(seed=5)[0]
    second = gym.make("sb3_gcslnf/FetchPush-v0").reset(seed=5)[0]
    for key in first:
        np.testing.assert_array_equal(first[key], second[key])


@pytest.mark.parametrize("make_env", [make_fetch_reach, make_fetch_push])
def test_fetch_wrappers_pass_both_env_checkers(make_env):
    from gymnasium.utils.env_checker import check_env as gymnasium_check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    gymnasium_check_env(make_env(), skip_render_check=True)  # "human" rendering needs a display
    sb3_check_env(make_env())
