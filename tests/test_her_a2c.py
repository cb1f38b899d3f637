"""HER A2C: its actor loss, entropy and reward by hand, softmax sampling and a learning check (SB3 conventions:
tests/test_conventions.py)."""

from __future__ import annotations

import math
import time

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.her_a2c import HerA2C, HerA2CPolicy
from sb3_gcslnf.her_a2c.losses import a2c_actor_loss, policy_entropy
from tests import algorithm_checks
from tests.algorithm_checks import POINT_MASS, action_scores, last_logged_row, observations
from tests.goal_envs import ContinuousPointEnv


def small_model(env=None, seed: int = 0, **kwargs) -> HerA2C:
    return algorithm_checks.small_model("her_a2c", env=gym.make(POINT_MASS) if env is None else env, seed=seed, **kwargs)


@pytest.fixture(scope="module")
def trained() -> HerA2C:
    return small_model().learn(200)


def test_actor_loss_by_hand_and_the_advantage_gets_no_gradient():
    log_probs = th.tensor([-0.5, -2.0, -0.1], requires_grad=True)
    advantages = th.tensor([1.0, -0.5, 2.0], requires_grad=True)
    loss = a2c_actor_loss(log_probs, advantages)
    assert loss.item() == pytest.approx(-(-0.5 * 1.0 + -2.0 * -0.5 + -0.1 * 2.0) / 3)
    loss.backward()
    np.testing.assert_allclose(log_probs.grad.numpy(), [-1.0 / 3, 0.5 / 3, -2.0 / 3])
    assert advantages.grad is None


def test_entropy_by_hand():
    probabilities = [[0.5, 0.25, 0.25], [1.0, 0.0, 0.0]]
    expected = -(0.5 * math.log(0.5) + 2 * 0.25 * math.log(0.25)) / 2  # the second row is certain: entropy 0
    log_pi = th.log(th.tensor(probabilities))
    assert policy_entropy(log_pi.clamp(min=-1e9)).item() == pytest.approx(expected, rel=1e-6)


def test_entropy_bonus_is_logged_and_changes_the_update(tmp_path):
    row = last_logged_row(small_model(), 150, tmp_path)
    assert 0 < row["train/entropy"] <= math.log(5) + 1e-6
    plain, bonus = small_model().learn(150), small_model(ent_coef=0.5).learn(150)
    assert not th.equal(plain.policy.logits_net[0].weight, bonus.policy.logits_net[0].weight)


def test_inverse_l2_reward_by_hand_and_from_the_env():
    achieved, goals = np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[3.0, 4.0], [1.0, 1.0]])
    np.testing.assert_allclose(small_model()._rewards(achieved, goals), [1 / 6, 1.0], rtol=1e-6)
    from_env = small_model(gym.make(POINT_MASS, reward_type="inverse_l2"), reward_type="env")
    np.testing.assert_allclose(from_env._rewards(achieved, goals), [1 / 6, 1.0], rtol=1e-6)
    with pytest.raises(ValueError, match="reward_type"):
        small_model(reward_type="l2")


def test_collection_samples_from_the_softmax_and_evaluation_is_greedy(trained):
    assert isinstance(trained.policy, HerA2CPolicy) and trained.learning_starts == 0
    obs = {key: np.repeat(value[:1], 400, axis=0) for key, value in observations().items()}
    greedy = action_scores(trained, obs).argmax(axis=1)
    np.testing.assert_array_equal(trained.predict(obs, deterministic=True)[0], greedy)
    sampled = trained.predict(obs, deterministic=False)[0]
    with th.no_grad():
        probabilities = th.softmax(th.as_tensor(action_scores(trained, obs)[0]), 0).numpy()
    frequencies = np.bincount(sampled, minlength=5) / len(sampled)
    np.testing.assert_allclose(frequencies, probabilities, atol=0.08)
    assert len(np.unique(trained.replay_buffer.actions[:200])) > 1


def test_logger_records_both_losses(tmp_path):
    row = last_logged_row(small_model(), 150, tmp_path)
    assert row["train/actor_loss"] != 0 and row["train/value_loss"] > 0 and "train/advantage" in row


def test_load_keeps_the_reward_settings(trained, tmp_path):
    trained.save(tmp_path / "model")
    loaded = HerA2C.load(tmp_path / "model")
    assert (loaded.reward_type, loaded.relabel_fraction, loaded.ent_coef) == ("inverse_l2", trained.relabel_fraction, 0.0)


def test_unsupported_action_space_is_refused():
    with pytest.raises(ValueError, match="supports Discrete action spaces"):
        small_model(ContinuousPointEnv())


@pytest.mark.slow
def test_her_a2c_learns_point_mass():
    start = time.perf_counter()
    model = HerA2C("MultiInputPolicy", POINT_MASS, seed=0).learn(10_000)
    distance = evaluate_final_distance(model, gym.make(POINT_MASS), n_episodes=50)["distance"].mean()
    print(f"HER A2C point mass: final distance {distance:.3f} after {time.perf_counter() - start:.0f} s")
    # A random policy ends about 1.05 away; eq. 15 as written (importance_clip=None) collapses to one action and
    # ends 0.7-0.95 away at 30k steps, the default (ratios truncated at 1) 0.05-0.12 (reproduction/benchmarks/results/sweeps/).
    assert distance < 0.4


def test_truncated_importance_ratios_and_normalized_advantages_by_hand():
    from sb3_gcslnf.her_a2c.losses import normalized, truncated_importance_ratios

    log_probs, behaviour = th.log(th.tensor([0.5, 0.1, 0.9])), th.log(th.tensor([0.25, 0.2, 0.3]))
    np.testing.assert_allclose(truncated_importance_ratios(log_probs, behaviour, 1.0).numpy(), [1.0, 0.5, 1.0], rtol=1e-6)
    np.testing.assert_allclose(truncated_importance_ratios(log_probs, behaviour, 10.0).numpy(), [2.0, 0.5, 3.0], rtol=1e-5)
    advantages = normalized(th.tensor([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(advantages.numpy(), [-1.0, 0.0, 1.0], atol=1e-6)
    weighted = a2c_actor_loss(th.tensor([-1.0, -2.0]), th.tensor([2.0, -1.0]), th.tensor([0.5, 1.0]))
    assert weighted.item() == pytest.approx(-(-1.0 * 2.0 * 0.5 + -2.0 * -1.0 * 1.0) / 2)


def test_the_buffer_records_the_behaviour_log_probabilities_of_the_softmax():
    model = small_model().learn(40)  # before the first episode ends: no update, the policy is the initial one
    fresh = small_model()
    stored = model.replay_buffer
    observations = th.as_tensor(stored.observations["observation"][:40, 0])
    goals = th.as_tensor(stored.observations["desired_goal"][:40, 0])
    with th.no_grad():
        log_pi = fresh.policy.log_policy(observations, goals)
    expected = log_pi.gather(1, th.as_tensor(stored.actions[:40, 0]).long().view(-1, 1)).squeeze(1).numpy()
    np.testing.assert_allclose(stored.behaviour_log_probs[:40, 0], expected, rtol=1e-5)


def test_the_options_change_the_update_and_are_logged(tmp_path):
    row = last_logged_row(small_model(importance_clip=1.0, normalize_advantage=True), 150, tmp_path)
    assert 0 < row["train/importance_ratio"] <= 1.0 and row["train/log_prob"] < 0
    plain, weighted = small_model(importance_clip=None).learn(150), small_model().learn(150)
    assert not th.equal(plain.policy.logits_net[0].weight, weighted.policy.logits_net[0].weight)
