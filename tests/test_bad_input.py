"""Bad input gets an error that names the problem."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers import FilterObservation, FlattenObservation, TimeLimit

from sb3_gcslnf import GCSL, GCSLNF, WGCSL, ContrastiveRL, HerA2C
from tests.goal_envs import MultiDiscreteGoalEnv, NaNAfterStepsEnv, NoComputeRewardEnv, ScalarRewardEnv, WrongShapeRewardEnv

POINT_MASS = "sb3_gcslnf/PointMass-v0"


def test_non_dict_observation_space():
    with pytest.raises(ValueError, match="needs a Dict observation space"):
        GCSLNF("MultiInputPolicy", FlattenObservation(gym.make(POINT_MASS)))


def test_missing_goal_key():
    env = FilterObservation(gym.make(POINT_MASS), ["observation", "achieved_goal"])
    with pytest.raises(ValueError, match="lacks the goal key\\(s\\) 'desired_goal'"):
        GCSLNF("MultiInputPolicy", env)


GCSL_WARM_UP = {"random_episodes": 2, "episode_length": 5}


@pytest.mark.parametrize("algorithm, kwargs", [(GCSLNF, {}), (GCSL, GCSL_WARM_UP), (ContrastiveRL, {}), (HerA2C, {})])
def test_the_algorithms_that_never_read_a_reward_train_without_compute_reward(algorithm, kwargs):
    env = TimeLimit(NoComputeRewardEnv(), max_episode_steps=5)
    model = algorithm("MultiInputPolicy", env, batch_size=8, policy_kwargs=dict(net_arch=[8]), **kwargs)
    model.learn(40)
    assert model._n_updates > 0


@pytest.mark.parametrize("build", [lambda env: WGCSL("MultiInputPolicy", env),
                                   lambda env: HerA2C("MultiInputPolicy", env, reward_type="env")])  # fmt: skip
def test_the_algorithms_rewarded_by_the_env_refuse_an_env_without_compute_reward(build):
    with pytest.raises(ValueError, match=r"(WGCSL|HerA2C) needs a compute_reward.*GCSLNF, GCSL and ContrastiveRL learn"):
        build(NoComputeRewardEnv())


@pytest.mark.parametrize(
    "env, message",
    [(ScalarRewardEnv(), "must accept batches of goals"), (WrongShapeRewardEnv(), "must be vectorised")],
)
def test_non_vectorised_compute_reward(env, message):
    with pytest.raises(ValueError, match=message):
        WGCSL("MultiInputPolicy", env)


def test_unsupported_action_space():
    with pytest.raises(ValueError, match="GCSLNF supports Discrete or Box action spaces; got MultiDiscrete"):
        GCSLNF("MultiInputPolicy", MultiDiscreteGoalEnv())


def test_unknown_policy_name():
    with pytest.raises(ValueError, match="takes 'MultiInputPolicy'"):
        GCSLNF("MlpPolicy", gym.make(POINT_MASS))


def test_nan_observation_during_training():
    model = GCSLNF("MultiInputPolicy", NaNAfterStepsEnv(), batch_size=8, policy_kwargs=dict(net_arch=[8]))
    with pytest.raises(ValueError, match="'observation' contains NaN"):
        model.learn(20)


def test_nan_observation_in_predict():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]))
    obs = {"observation": np.array([np.nan, 0.0]), "achieved_goal": np.zeros(2), "desired_goal": np.zeros(2)}
    with pytest.raises(ValueError, match="'observation' contains NaN"):
        model.predict(obs)


def test_set_env_checks_the_new_env():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]))
    with pytest.raises(ValueError, match="needs a Dict observation space"):
        model.set_env(FlattenObservation(gym.make(POINT_MASS)))
    wgcsl = WGCSL("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]))
    with pytest.raises(ValueError, match="WGCSL needs a compute_reward"):
        wgcsl.set_env(NoComputeRewardEnv())


def test_replay_buffer_class_must_know_episodes():
    from stable_baselines3.common.buffers import DictReplayBuffer

    with pytest.raises(ValueError, match="EpisodeReplayBuffer"):
        GCSLNF("MultiInputPolicy", POINT_MASS, replay_buffer_class=DictReplayBuffer)


def test_distance_threshold_must_be_positive():
    with pytest.raises(ValueError, match="threshold n must be a positive"):
        GCSLNF("MultiInputPolicy", POINT_MASS, distance_kwargs=dict(threshold=0))


def test_a_buffer_too_small_for_two_episodes_is_refused_at_construction():
    with pytest.raises(ValueError, match=r"buffer_size 75 .* at least 150 per column \(buffer_size >= 150\)"):
        GCSLNF("MultiInputPolicy", POINT_MASS, buffer_size=75)
    GCSLNF("MultiInputPolicy", POINT_MASS, buffer_size=150, policy_kwargs=dict(net_arch=[8]))


def test_a_buffer_too_small_for_an_env_without_spec_warns_once_that_nothing_trains():
    from tests.goal_envs import ContinuousPointEnv

    model = GCSLNF("MultiInputPolicy", ContinuousPointEnv(horizon=20), buffer_size=30, batch_size=8,
                   policy_kwargs=dict(net_arch=[8]), distance_kwargs=dict(net_arch=[8]))  # fmt: skip
    with pytest.warns(UserWarning, match=r"GCSLNF cannot train: \d+ episodes have finished but the buffer keeps 1 of the 2"):
        model.learn(200)
    assert model._n_updates == 0


@pytest.mark.parametrize(
    "x, message",
    [
        (np.zeros(3), r"x must be a goal of shape \(2,\) or a batch of them, got shape \(3,\)"),
        (np.float32(0.5), r"x must be a goal of shape \(2,\) or a batch of them, got shape \(\)"),
        (np.zeros((4, 3)), r"got shape \(4, 3\)"),
        (np.array([[np.nan, 0.0]]), "x contains NaN or inf"),
    ],
)
def test_predict_proximity_names_what_is_wrong_with_its_input(x, message):
    model = GCSLNF("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]), distance_kwargs=dict(net_arch=[8]))
    with pytest.raises(ValueError, match=message):
        model.predict_proximity(x, np.zeros(2))


def test_predict_proximity_takes_single_goals_and_any_strides():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, policy_kwargs=dict(net_arch=[8]), distance_kwargs=dict(net_arch=[8]))
    goals = np.arange(12, dtype=np.float64).reshape(6, 2) / 12
    reversed_goals = goals[::-1]  # a negative stride
    np.testing.assert_allclose(
        model.predict_proximity(reversed_goals, goals), model.predict_proximity(goals[::-1].copy(), goals)
    )
    assert model.predict_proximity([0.1, 0.2], [0.1, 0.2]).shape == (1,)
    with pytest.raises(ValueError, match="as many goals"):
        model.predict_proximity(goals, goals[:2])
