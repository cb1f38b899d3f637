"""Weighted GCSL: its weights and losses by hand, the rising percentile and a learning check (SB3 conventions:
tests/test_conventions.py)."""

from __future__ import annotations

import math
import time

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.common.td_algorithm import td_targets, td_value_loss
from sb3_gcslnf.wgcsl import WGCSL, WGCSLPolicy
from sb3_gcslnf.wgcsl.losses import wgcsl_policy_loss, wgcsl_weights
from tests import algorithm_checks
from tests.algorithm_checks import POINT_MASS, action_scores, last_logged_row, observations
from tests.goal_envs import ContinuousPointEnv


def small_model(env=None, seed: int = 0, **kwargs) -> WGCSL:
    return algorithm_checks.small_model("wgcsl", env=gym.make(POINT_MASS) if env is None else env, seed=seed, **kwargs)


@pytest.fixture(scope="module")
def trained() -> WGCSL:
    return small_model().learn(250)


def test_weights_follow_eq_18_by_hand():
    advantages, offsets = [-1.0, 0.5, 3.0, 0.0], [1, 2, 3, 0]
    gamma, clip_max, low = 0.9, 10.0, 0.05
    # the median of the four advantages, linearly interpolated: (0.0 + 0.5) / 2
    threshold = 0.25
    expected = [
        gamma**h * min(math.exp(a), clip_max) * (1.0 if a >= threshold else low)
        for a, h in zip(advantages, offsets, strict=True)
    ]
    weights = wgcsl_weights(th.tensor(advantages), th.tensor(offsets), gamma, 50.0, clip_max, low)
    np.testing.assert_allclose(weights.numpy(), expected, rtol=1e-6)
    # percentile 0: every advantage passes the threshold
    everyone = wgcsl_weights(th.tensor(advantages), th.tensor(offsets), gamma, 0.0, clip_max, low)
    unfiltered = [gamma**h * min(math.exp(a), clip_max) for a, h in zip(advantages, offsets, strict=True)]
    np.testing.assert_allclose(everyone.numpy(), unfiltered, rtol=1e-6)


def test_policy_loss_is_the_weighted_negative_log_likelihood():
    log_probs, weights = [-0.5, -2.0, -0.1], [1.0, 0.05, 10.0]
    expected = -sum(w * lp for w, lp in zip(weights, log_probs, strict=True)) / 3
    assert wgcsl_policy_loss(th.tensor(log_probs), th.tensor(weights)).item() == pytest.approx(expected)


def test_td_targets_and_loss_by_hand():
    rewards, next_values, terminated = [-1.0, 0.0, -1.0], [-5.0, -2.0, -3.0], [False, False, True]
    values = [-4.0, -1.0, 0.5]
    gamma = 0.99
    expected_targets = [r + gamma * (0.0 if d else 1.0) * v for r, v, d in zip(rewards, next_values, terminated, strict=True)]
    targets = td_targets(th.tensor(rewards), th.tensor(next_values), th.tensor(terminated), gamma)
    np.testing.assert_allclose(targets.numpy(), expected_targets, rtol=1e-6)
    expected_loss = sum((t - v) ** 2 for t, v in zip(expected_targets, values, strict=True)) / 3
    assert td_value_loss(th.tensor(values), targets).item() == pytest.approx(expected_loss, rel=1e-6)


def test_rewards_come_from_the_env():
    model = small_model(gym.make(POINT_MASS, reward_type="l2"))
    achieved, goals = np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[3.0, 4.0], [1.0, 1.0]])
    np.testing.assert_allclose(model._rewards(achieved, goals), [-5.0, 0.0])
    np.testing.assert_allclose(small_model()._rewards(achieved, goals), [-1.0, 0.0])  # sparse by default


def test_percentile_rises_linearly_to_its_maximum(tmp_path):
    model = small_model()
    row = last_logged_row(model, 300, tmp_path)
    # the last row holds the update after step 299 of 300 (one gradient step per train call)
    assert row["train/advantage_percentile"] == pytest.approx(80 * 299 / 300)
    for key in ("train/actor_loss", "train/value_loss", "train/weight"):
        assert row[key] > 0, key
    assert "train/advantage" in row
    assert model.advantage_percentile == pytest.approx(80.0)


def test_target_network_trails_the_value_network(trained):
    policy = trained.policy
    assert isinstance(policy, WGCSLPolicy)
    assert not any(p.requires_grad for p in policy.value_target.parameters())
    pairs = zip(policy.value_net.parameters(), policy.value_target.parameters(), strict=True)
    assert max((a - b).abs().max().item() for a, b in pairs) > 0


def test_acts_greedily_after_the_random_episodes(trained):
    assert trained.learning_starts == 100 and trained._n_updates > 0
    obs = observations()
    np.testing.assert_array_equal(trained.predict(obs, deterministic=False)[0], action_scores(trained, obs).argmax(axis=1))


def test_load_without_env_keeps_the_weights_and_asks_for_the_env_to_train(trained, tmp_path):
    trained.save(tmp_path / "model")
    loaded = WGCSL.load(tmp_path / "model")
    assert loaded.clip_max == trained.clip_max and loaded.max_percentile == trained.max_percentile
    with pytest.raises(RuntimeError, match="needs an env"):
        loaded._rewards(np.zeros((2, 2)), np.zeros((2, 2)))


def test_unsupported_action_space_is_refused():
    with pytest.raises(ValueError, match="supports Discrete action spaces"):
        small_model(ContinuousPointEnv(), random_episodes=0)


@pytest.mark.slow
def test_wgcsl_learns_point_mass():
    start = time.perf_counter()
    model = WGCSL("MultiInputPolicy", POINT_MASS, random_episodes=20, seed=0).learn(8000)
    distance = evaluate_final_distance(model, gym.make(POINT_MASS), n_episodes=50)["distance"].mean()
    print(f"WGCSL point mass: final distance {distance:.3f} after {time.perf_counter() - start:.0f} s")
    assert distance < 0.6  # a random policy ends about 1.05 away
