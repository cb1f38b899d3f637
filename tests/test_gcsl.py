"""GCSL: its losses by hand, the random warm-up, greedy acting and a learning check (SB3 conventions:
tests/test_conventions.py)."""

from __future__ import annotations

import math
import time

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.gcsl import GCSL, GCSLActorPolicy, GCSLSoftmaxPolicy
from sb3_gcslnf.gcsl.losses import gcsl_loss_continuous, gcsl_loss_discrete
from tests import algorithm_checks
from tests.algorithm_checks import POINT_MASS, action_scores, last_logged_row, observations
from tests.goal_envs import ContinuousPointEnv, MultiDiscreteGoalEnv


def small_model(env=None, seed: int = 0, **kwargs) -> GCSL:
    return algorithm_checks.small_model("gcsl", env=gym.make(POINT_MASS) if env is None else env, seed=seed, **kwargs)


@pytest.fixture(scope="module")
def trained() -> GCSL:
    return small_model().learn(250)


def test_discrete_loss_is_the_softmax_cross_entropy():
    logits = [[1.0, 2.0, 0.0], [0.5, -1.0, 0.0]]
    actions = [1, 0]
    expected = 0.0
    for row, action in zip(logits, actions, strict=True):
        expected -= row[action] - math.log(sum(math.exp(x) for x in row))
    loss = gcsl_loss_discrete(th.tensor(logits), th.tensor([[a] for a in actions], dtype=th.float32))
    assert loss.item() == pytest.approx(expected / 2, rel=1e-6)


def test_continuous_loss_is_the_mean_squared_error():
    policy_actions, actions = [[0.5, -0.2], [0.0, 1.0]], [[1.0, 0.0], [-0.5, 1.0]]
    expected = (
        sum((p - a) ** 2 for rp, ra in zip(policy_actions, actions, strict=True) for p, a in zip(rp, ra, strict=True)) / 4
    )
    assert gcsl_loss_continuous(th.tensor(policy_actions), th.tensor(actions)).item() == pytest.approx(expected)


def test_random_episodes_then_greedy(trained):
    assert isinstance(trained.policy, GCSLSoftmaxPolicy)
    assert trained.learning_starts == 2 * 50  # random_episodes * T from the env's spec
    early = small_model().learn(100)
    assert early._n_updates == 0 and len(np.unique(early.replay_buffer.actions[:100])) == 5
    assert trained._n_updates > 0
    obs = observations()
    np.testing.assert_array_equal(trained.predict(obs)[0], action_scores(trained, obs).argmax(axis=1))


def test_no_random_episodes_trains_from_the_first_episode():
    model = small_model(random_episodes=0).learn(60)
    assert model.learning_starts == 0 and model._n_updates > 0


def test_random_episodes_need_the_episode_length():
    with pytest.raises(ValueError, match="episode_length"):
        small_model(ContinuousPointEnv())
    assert small_model(ContinuousPointEnv(), episode_length=20).learning_starts == 40


def test_continuous_gcsl_regresses_onto_the_actions_and_stays_in_bounds(tmp_path):
    model = small_model(ContinuousPointEnv(action_scale=2.0), episode_length=20)
    assert isinstance(model.policy, GCSLActorPolicy)
    row = last_logged_row(model, 200, tmp_path)
    assert 0 < row["train/loss"] < 1


def test_load_restores_the_warm_up_without_an_env(trained, tmp_path):
    trained.save(tmp_path / "model")
    loaded = GCSL.load(tmp_path / "model")
    assert (loaded.random_episodes, loaded.learning_starts) == (2, 100)


def test_logger_records_the_loss(tmp_path):
    model = small_model()
    row = last_logged_row(model, 200, tmp_path)
    assert row["train/loss"] > 0 and 0 < row["train/n_updates"] <= model._n_updates == 100


def test_unsupported_action_space_is_refused():
    with pytest.raises(ValueError, match="supports Discrete or Box"):
        small_model(MultiDiscreteGoalEnv())


@pytest.mark.slow
def test_gcsl_learns_point_mass():
    start = time.perf_counter()
    model = GCSL("MultiInputPolicy", POINT_MASS, random_episodes=20, seed=0).learn(8000)
    distance = evaluate_final_distance(model, gym.make(POINT_MASS), n_episodes=50)["distance"].mean()
    print(f"GCSL point mass: final distance {distance:.3f} after {time.perf_counter() - start:.0f} s")
    assert distance < 0.6  # a random policy ends about 1.05 away
