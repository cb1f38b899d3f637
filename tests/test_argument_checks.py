"""Bad input to the library, refused with a message naming it: out-of-range or mistyped arguments of every
algorithm and of an rl-zoo3 file, NaN observations, predict's shapes, non-numeric actions; and the final distance
repeats for a seed."""

from __future__ import annotations

import inspect

import gymnasium as gym
import numpy as np
import pytest

from sb3_gcslnf import ALGORITHMS, GCSLNF, evaluate_final_distance, make_her_dqn
from tests.algorithm_checks import POINT_MASS


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_refuses_out_of_range_or_mistyped_arguments_naming_them(name):
    entry = ALGORITHMS[name]
    env_id = POINT_MASS if entry.supports(gym.make(POINT_MASS).action_space) else "sb3_gcslnf/CarPointMass-v0"
    accepted = inspect.signature(entry.model_class.__init__).parameters
    for argument, value in [("batch_size", 0), ("batch_size", -1), ("gamma", 1.5), ("gamma", "0.9"), ("learning_rate", 0)]:
        if argument not in accepted:  # ContrastiveRL has no gamma
            continue
        with pytest.raises(ValueError, match=rf"{argument} must be"):
            entry.make(gym.make(env_id, **entry.env_kwargs), **{argument: value})


def test_the_package_algorithms_check_their_own_arguments():
    for name, argument, value in [("gcslnf", "alpha", -1), ("her_a2c", "importance_clip", -1),
                                  ("wgcsl", "max_percentile", 101), ("gcsl", "random_episodes", -1),
                                  ("crl", "logsumexp_coef", -0.5)]:  # fmt: skip
        with pytest.raises(ValueError, match=rf"{argument} must be"):
            ALGORITHMS[name].make(gym.make(POINT_MASS), **{argument: value})


class NaNAfter(gym.Wrapper):
    """Observations turn NaN after ``steps`` steps."""

    def __init__(self, env: gym.Env, steps: int):
        super().__init__(env)
        self.steps, self.count = steps, 0

    def step(self, action):
        observation, *rest = self.env.step(action)
        self.count += 1
        if self.count > self.steps:
            observation = {**observation, "observation": np.full_like(observation["observation"], np.nan)}
        return observation, *rest

    def compute_reward(self, *args):
        return self.env.unwrapped.compute_reward(*args)


@pytest.mark.parametrize("name", ["her_dqn", "her_dqn_tuned"])
def test_the_her_baselines_refuse_nan_observations(name):
    model = ALGORITHMS[name].make(NaNAfter(gym.make(POINT_MASS, reward_type="l2"), 30))
    with pytest.raises(ValueError, match="found nan in observations"):
        model.learn(200)


def test_predict_checks_the_shape_of_every_key_and_the_batch_sizes():
    model = GCSLNF("MultiInputPolicy", POINT_MASS)
    observation = {key: np.zeros(2, np.float32) for key in ("observation", "achieved_goal", "desired_goal")}
    with pytest.raises(ValueError, match=r"observation key 'desired_goal' has shape \(3,\); expected \(2,\)"):
        model.predict({**observation, "desired_goal": np.zeros(3)})
    batch = {key: np.zeros((4, 2), np.float32) for key in observation}
    with pytest.raises(ValueError, match="different batch sizes: achieved_goal 4, desired_goal 3, observation 4"):
        model.predict({**batch, "desired_goal": np.zeros((3, 2))})
    assert model.predict(batch)[0].shape == (4,)


@pytest.mark.parametrize("env_id", ["sb3_gcslnf/CarPointMass-v0", "sb3_gcslnf/CarFourRoom-v0", "sb3_gcslnf/FetchReach-v0"])
def test_box_envs_refuse_non_numeric_actions_naming_env_and_action(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"Env: action must be numbers of shape \(4,\), got 'abc'"):
        env.step("abc")


def test_the_final_distance_repeats_for_a_seed():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, seed=0)
    env = gym.make(POINT_MASS)
    first, second = (evaluate_final_distance(model, env, n_episodes=4, seed=7)["distance"] for _ in range(2))
    np.testing.assert_array_equal(first, second)
    with pytest.raises(ValueError, match="n_episodes must be an integer >= 1, got 0"):
        evaluate_final_distance(model, env, n_episodes=0)


def test_the_zoo_checks_a_yml_files_values_and_refuses_an_empty_one(tmp_path):
    from sb3_gcslnf.zoo.launcher import zoo_arguments

    bad = tmp_path / "bad.yml"
    bad.write_text("sb3_gcslnf/PointMass-v0:\n  gamma: 3\n  batch_size: -5\n")
    for algo in ("gcslnf", "her_dqn"):  # the package's and SB3's classes alike
        with pytest.raises(SystemExit, match=r"bad\.yml \[sb3_gcslnf/PointMass-v0\]: gamma must be in \[0, 1\], got 3"):
            zoo_arguments("train", ["--algo", algo, "--env", "sb3_gcslnf/PointMass-v0", "-conf", str(bad)])
    empty = tmp_path / "empty.yml"
    empty.write_text("")
    with pytest.raises(SystemExit, match="holds no settings"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/PointMass-v0", "-conf", str(empty)])
    with pytest.raises(SystemExit, match="has no entry for --env sb3_gcslnf/FourRoom-v0"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/FourRoom-v0", "-conf", str(bad)])


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_refuses_a_mistyped_seed_and_negative_layer_sizes_naming_them(name):
    entry = ALGORITHMS[name]
    env_id = POINT_MASS if entry.supports(gym.make(POINT_MASS).action_space) else "sb3_gcslnf/CarPointMass-v0"
    for seed in ("x", -1, 2**32, 1.5):
        with pytest.raises(ValueError, match=r": seed must be an integer in \[0, 2\*\*32 - 1\] \(numpy's seeds\) or None"):
            entry.make(gym.make(env_id, **entry.env_kwargs), seed=seed)
    for net_arch in ([-1], [64, 0], "64", [2.5]):
        with pytest.raises(ValueError, match=r"policy_kwargs: net_arch must be a list of hidden layer sizes \(integers"):
            entry.make(gym.make(env_id, **entry.env_kwargs), policy_kwargs=dict(net_arch=net_arch))


def test_predict_refuses_an_extra_key_or_a_flat_array_naming_them():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]))
    observation = {key: np.zeros(2, np.float32) for key in ("observation", "achieved_goal", "desired_goal")}
    with pytest.raises(ValueError, match=r"the observation has the key\(s\) 'goal' the observation space lacks: 'ach"):
        model.predict({**observation, "goal": np.zeros(2, np.float32)})
    with pytest.raises(ValueError, match=r"the observation must be a dict with the keys .*, got a ndarray of shape \(6,\)"):
        model.predict(np.zeros(6, np.float32))
    assert model.predict(observation)[0].shape == ()


SMALL_GCSLNF = dict(policy_kwargs=dict(net_arch=[8]), distance_kwargs=dict(net_arch=[8]), batch_size=16, buffer_size=1000)


def assert_load_refused_and_buffer_kept(model: GCSLNF, path, message: str) -> None:
    """``model.load_replay_buffer(path)`` raises a ValueError matching ``message`` and leaves the model's buffer."""
    kept = model.replay_buffer
    with pytest.raises(ValueError, match=message):
        model.load_replay_buffer(path)
    assert model.replay_buffer is kept


def test_a_replay_buffer_of_other_shapes_is_refused_at_load_naming_them(tmp_path):
    GCSLNF("MultiInputPolicy", "sb3_gcslnf/Pusher-v0", **SMALL_GCSLNF).save_replay_buffer(
        tmp_path / "pusher"
    )  # 4-d, 5 actions
    named = {POINT_MASS: r"'achieved_goal': \(4,\).*takes \{'achieved_goal': \(2,\)",  # other observations
             "sb3_gcslnf/CarPointMass-v0": r"'actions': Discrete\(5\)\}; this GCSLNF takes .*'actions': \(4,"}  # fmt: skip
    for env_id, shapes in named.items():
        model = GCSLNF("MultiInputPolicy", env_id, **SMALL_GCSLNF)
        assert_load_refused_and_buffer_kept(
            model, tmp_path / "pusher", rf"the replay buffer in .*pusher.* holds \{{.*{shapes}"
        )
    model.learn(60)  # on the buffer it kept


def test_a_her_replay_buffer_is_refused_by_gcslnf_and_its_own_buffer_kept(tmp_path):
    her = make_her_dqn(POINT_MASS, buffer_size=1000, learning_starts=60)
    her.learn(80)
    her.save_replay_buffer(tmp_path / "her")
    model = GCSLNF("MultiInputPolicy", POINT_MASS, **SMALL_GCSLNF)
    assert_load_refused_and_buffer_kept(
        model, tmp_path / "her", r"GCSLNF needs a EpisodeReplayBuffer, the file holds a .*HerReplayBuffer"
    )
    model.learn(60)  # on the buffer it kept


def test_a_yml_files_distance_threshold_and_a_string_distance_kwargs_are_refused_naming_them(tmp_path):
    from sb3_gcslnf.zoo.launcher import zoo_arguments

    bad = tmp_path / "bad.yml"
    for threshold in ("-1", "'x'", "0"):
        bad.write_text(f"sb3_gcslnf/FetchReach-v0:\n  n_timesteps: 100\n  env_kwargs:\n    distance_threshold: {threshold}\n")
        with pytest.raises(SystemExit, match=r"FetchReach-v0\] env_kwargs: distance_threshold must be .*in \(0, inf\)"):
            zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/FetchReach-v0", "-conf", str(bad)])
    bad.write_text("sb3_gcslnf/PointMass-v0:\n  n_timesteps: 100\n  distance_kwargs: 'dict(threshold=5)'\n")
    with pytest.raises(SystemExit, match=r"\[sb3_gcslnf/PointMass-v0\]: distance_kwargs must be a mapping of keyword"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/PointMass-v0", "-conf", str(bad)])
    with pytest.raises(ValueError, match=r"GCSLNF: distance_kwargs must be a mapping .* got 'dict\(threshold=5\)'"):
        GCSLNF("MultiInputPolicy", POINT_MASS, distance_kwargs="dict(threshold=5)")
