"""GCSLNF follows SB3's conventions: save/load, predict, seeding, logging, callbacks, VecEnvs."""

from __future__ import annotations

import csv

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

from sb3_gcslnf import GCSLNF, evaluate_final_distance
from sb3_gcslnf.common.policies import ContinuousGoalPolicy, DiscreteGoalPolicy
from tests.goal_envs import ContinuousPointEnv

POINT_MASS = "sb3_gcslnf/PointMass-v0"
SMALL = dict(
    batch_size=32,
    policy_kwargs=dict(net_arch=[32, 32]),
    distance_kwargs=dict(net_arch=[32, 32]),
)


def small_model(env=POINT_MASS, **kwargs) -> GCSLNF:
    return GCSLNF("MultiInputPolicy", env, seed=kwargs.pop("seed", 0), **{**SMALL, **kwargs})


def parameters(model: GCSLNF) -> list[np.ndarray]:
    return [p.detach().cpu().numpy().copy() for p in [*model.policy.parameters(), *model.distance.parameters()]]


def observations(n: int = 16, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    goals = rng.uniform(-1, 1, size=(2, n, 2)).astype(np.float32)
    return {"observation": goals[0], "achieved_goal": goals[0], "desired_goal": goals[1]}


@pytest.fixture(scope="module")
def trained() -> GCSLNF:
    return small_model().learn(300)


def test_multi_input_policy_resolves_by_action_space():
    assert isinstance(small_model().policy, DiscreteGoalPolicy)
    assert isinstance(small_model(ContinuousPointEnv()).policy, ContinuousGoalPolicy)


def test_training_changes_both_networks_and_predict_is_greedy(trained):
    fresh = small_model()
    assert any(not np.allclose(a, b) for a, b in zip(parameters(fresh), parameters(trained)))
    obs = observations()
    actions, _ = trained.predict(obs, deterministic=True)
    with th.no_grad():
        scores = trained.policy.action_scores({k: th.as_tensor(v) for k, v in obs.items()}).numpy()
    np.testing.assert_array_equal(actions, scores.argmax(axis=1))


def test_same_seed_gives_identical_parameters():
    first, second = small_model(seed=3).learn(200), small_model(seed=3).learn(200)
    for a, b in zip(parameters(first), parameters(second)):
        np.testing.assert_array_equal(a, b)
    assert any(not np.array_equal(a, b) for a, b in zip(parameters(first), parameters(small_model(seed=4).learn(200))))


@pytest.mark.parametrize("with_env", [True, False])
def test_save_load_round_trip(trained, tmp_path, with_env):
    trained.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model", env=gym.make(POINT_MASS) if with_env else None)
    for a, b in zip(parameters(trained), parameters(loaded)):
        np.testing.assert_array_equal(a, b)
    obs = observations()
    np.testing.assert_array_equal(trained.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    np.testing.assert_allclose(
        trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"]),
        loaded.predict_proximity(obs["achieved_goal"], obs["desired_goal"]),
    )
    assert loaded.alpha == trained.alpha and loaded.distance.threshold == trained.distance.threshold


def test_optimizer_state_survives_save_load(trained, tmp_path):
    trained.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model")
    for name in ("policy.optimizer", "distance.optimizer"):
        saved, restored = (eval(f"m.{name}", {"m": m}).state_dict()["state"] for m in (trained, loaded))
        assert saved.keys() == restored.keys() and len(saved) > 0
        for key in saved:
            th.testing.assert_close(saved[key]["exp_avg"], restored[key]["exp_avg"])


def test_replay_buffer_round_trip(trained, tmp_path):
    trained.save_replay_buffer(tmp_path / "buffer")
    other = small_model()
    other.load_replay_buffer(tmp_path / "buffer")
    saved, loaded = trained.replay_buffer, other.replay_buffer
    for key in saved.observations:
        np.testing.assert_array_equal(saved.observations[key], loaded.observations[key])
        np.testing.assert_array_equal(saved.next_observations[key], loaded.next_observations[key])
    np.testing.assert_array_equal(saved.episode_length, loaded.episode_length)
    assert saved.n_finished_episodes == loaded.n_finished_episodes > 0
    np.random.seed(7)
    first = saved.sample_original(64)
    np.random.seed(7)
    second = loaded.sample_original(64)
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)


def test_logger_records_the_paper_losses(tmp_path):
    model = small_model()
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(300, log_interval=1)
    with open(tmp_path / "progress.csv") as handle:
        rows = list(csv.DictReader(handle))
    last = rows[-1]
    for key in ("train/loss_plus", "train/loss_original", "train/loss_distance", "train/original_fraction"):
        assert float(last[key]) > 0, key
    plus, original = float(last["train/loss_plus"]), float(last["train/loss_original"])
    assert float(last["train/original_fraction"]) == pytest.approx(original / (original + plus), rel=0.3)
    assert 0 < float(last["train/original_fraction"]) < 1


def test_continuous_actions_learn_and_stay_in_bounds(tmp_path):
    env = ContinuousPointEnv(action_scale=2.0)
    model = small_model(env)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(200, log_interval=1)
    with open(tmp_path / "progress.csv") as handle:
        last = list(csv.DictReader(handle))[-1]
    assert float(last["train/actor_loss"]) < 0
    actions, _ = model.predict(observations(), deterministic=True)
    assert actions.shape == (16, 2) and np.all(np.abs(actions) <= 2.0)
    assert np.abs(model.replay_buffer.actions).max() <= 1.0  # stored scaled to [-1, 1], as SB3 does


@pytest.mark.parametrize("vec_env_cls", [DummyVecEnv, SubprocVecEnv])
def test_vectorised_envs_fill_episodes_per_column(vec_env_cls):
    n_envs = 3 if vec_env_cls is DummyVecEnv else 2
    # "module:id" makes worker processes import the package that registers the env
    env = make_vec_env(f"sb3_gcslnf:{POINT_MASS}", n_envs=n_envs, seed=0, vec_env_cls=vec_env_cls)
    model = small_model(env).learn(50 * n_envs * 2 + n_envs)
    assert model.replay_buffer.n_finished_episodes == 2 * n_envs
    assert model._n_updates > 0
    env.close()


def test_eval_callback_and_progress_bar(tmp_path):
    callback = EvalCallback(gym.make(POINT_MASS), eval_freq=100, n_eval_episodes=2, log_path=str(tmp_path))
    small_model().learn(200, callback=callback, progress_bar=True)
    assert callback.evaluations_timesteps == [100, 200]


def test_set_env_and_continue_training():
    model = small_model().learn(120)
    model.set_env(gym.make(POINT_MASS))
    model.learn(80, reset_num_timesteps=False)
    assert model.num_timesteps == 200
    assert model.replay_buffer.n_finished_episodes >= 3


def test_predict_proximity_is_a_probability_per_pair(trained):
    obs = observations(10)
    proximity = trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"])
    assert proximity.shape == (10,) and np.all((proximity > 0) & (proximity < 1))
    with pytest.raises(ValueError, match="same shape"):
        trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"][:3])


def test_evaluate_final_distance_reports_every_distance_key(trained):
    results = evaluate_final_distance(trained, make_vec_env(POINT_MASS, n_envs=2, seed=0), n_episodes=5)
    assert set(results) == {"distance", "is_success"}
    assert results["distance"].shape == (5,) and np.all(results["distance"] >= 0)
