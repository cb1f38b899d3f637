"""ContrastiveRL (Contrastive GCRL, paper appendix A): losses by hand, the critic's factorisation, the actor
(SB3 conventions: tests/test_conventions.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.crl import ContinuousContrastivePolicy, ContrastiveRL, DiscreteContrastivePolicy
from sb3_gcslnf.crl.losses import actor_loss, binary_nce_loss, logits_accuracy, logsumexp_penalty
from tests.algorithm_checks import POINT_MASS, action_scores, last_logged_row, observations, small_model


def as_tensors(obs: dict[str, np.ndarray]) -> dict[str, th.Tensor]:
    return {key: th.as_tensor(value) for key, value in obs.items()}


@pytest.fixture(scope="module")
def discrete() -> ContrastiveRL:
    return small_model("crl").learn(250)


@pytest.fixture(scope="module")
def continuous() -> ContrastiveRL:
    return small_model("crl", "box").learn(150)


def softplus(x: float) -> float:
    return math.log1p(math.exp(x))


def test_binary_nce_on_a_two_by_two_matrix_by_hand():
    # rows (s_i, a_i), columns g_j: diagonal positives, off-diagonal negatives (eq. 20)
    f = [[1.5, -0.5], [2.0, -1.0]]
    positives = (-math.log(1 / (1 + math.exp(-f[0][0]))) - math.log(1 / (1 + math.exp(-f[1][1])))) / 2
    negatives = (-math.log(1 - 1 / (1 + math.exp(-f[0][1]))) - math.log(1 - 1 / (1 + math.exp(-f[1][0])))) / 2
    assert binary_nce_loss(th.tensor(f)).item() == pytest.approx(positives + negatives, rel=1e-6)
    assert positives == pytest.approx((softplus(-1.5) + softplus(1.0)) / 2)
    assert logits_accuracy(th.tensor(f)).item() == 0.5  # row 0 prefers its own goal, row 1 the other one
    assert actor_loss(th.tensor([1.0, 3.0])).item() == -2.0


def test_logsumexp_penalty_by_hand_and_as_an_option():
    logits = th.tensor([[0.0, 0.0], [1.0, 1.0]])
    expected = (math.log(2) ** 2 + (1 + math.log(2)) ** 2) / 2
    assert logsumexp_penalty(logits).item() == pytest.approx(expected, rel=1e-6)
    plain, penalised = (small_model("crl", logsumexp_coef=coef).learn(150) for coef in (0.0, 1.0))
    assert penalised.logsumexp_coef == 1.0
    assert any(not th.equal(a, b) for a, b in zip(plain.policy.parameters(), penalised.policy.parameters(), strict=True))


def test_multi_input_policy_resolves_by_action_space(discrete, continuous):
    assert isinstance(discrete.policy, DiscreteContrastivePolicy)
    assert isinstance(continuous.policy, ContinuousContrastivePolicy)
    assert discrete.policy.critic.goal_encoder[-1].out_features == 8
    assert ContrastiveRL("MultiInputPolicy", POINT_MASS).policy.representation_dim == 64


def test_discrete_critic_is_an_inner_product_and_predict_is_greedy(discrete):
    obs = as_tensors(observations(6))
    policy = discrete.policy
    with th.no_grad():
        scores = policy.action_scores(obs)
        for action in range(5):
            actions = th.full((6,), action)
            logits = policy.critic_logits(obs["observation"], actions, obs["desired_goal"])
            phi = policy.state_action_representation(obs["observation"], actions)
            psi = policy.critic.goal(obs["desired_goal"])
            th.testing.assert_close(logits, phi @ psi.T)
            th.testing.assert_close(scores[:, action], logits.diagonal())
    assert scores.shape == (6, 5)
    np.testing.assert_array_equal(discrete.predict(observations(6), deterministic=True)[0], scores.argmax(1).numpy())


def test_continuous_actor_maximises_the_critic_and_stays_in_bounds(continuous):
    obs = observations()
    actions, _ = continuous.predict(obs, deterministic=True)
    assert actions.shape == (16, 2) and np.all(np.abs(actions) <= 2.0)
    assert np.abs(continuous.replay_buffer.actions).max() <= 1.0  # stored scaled to [-1, 1], as SB3 does
    obs = as_tensors(obs)
    with th.no_grad():
        scaled = th.as_tensor(continuous.policy.scale_action(actions))
        logits = continuous.policy.critic_logits(obs["observation"], scaled, obs["desired_goal"]).diagonal()
        th.testing.assert_close(logits, continuous.policy.policy_action_logits(obs["observation"], obs["desired_goal"]))


def test_logger_records_critic_and_actor_losses(tmp_path):
    row = last_logged_row(small_model("crl", "box"), 100, tmp_path)
    assert row["train/critic_loss"] > 0
    assert 0 <= row["train/logits_accuracy"] <= 1
    assert "train/actor_loss" in row


def test_representation_size_survives_save_load(discrete, tmp_path):
    discrete.save(tmp_path / "model")
    assert ContrastiveRL.load(tmp_path / "model").policy.representation_dim == 8


def test_discounted_future_goals_are_an_option_that_changes_training():
    uniform, discounted = (small_model("crl", future_discount=d).learn(150) for d in (None, 0.9))
    assert discounted.future_discount == 0.9
    assert any(not th.equal(a, b) for a, b in zip(uniform.policy.parameters(), discounted.policy.parameters(), strict=True))
    with pytest.raises(ValueError, match="future_discount"):
        small_model("crl", future_discount=1.0)


def test_sampling_temperature_samples_softmax_of_the_critic_when_collecting(tmp_path):
    model = small_model("crl", policy_kwargs={"sampling_temperature": 0.5}).learn(250)
    obs = {key: np.repeat(value[:1], 4000, axis=0) for key, value in observations(1).items()}
    scores = action_scores(model, {key: value[:1] for key, value in obs.items()})[0]
    expected = np.exp((scores - scores.max()) / 0.5)
    th.manual_seed(0)
    sampled = model.predict(obs, deterministic=False)[0]
    np.testing.assert_allclose(np.bincount(sampled, minlength=5) / 4000, expected / expected.sum(), atol=0.03)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], scores.argmax())
    model.save(tmp_path / "model")
    assert ContrastiveRL.load(tmp_path / "model").policy.sampling_temperature == 0.5
    with pytest.raises(ValueError, match="sampling_temperature"):
        small_model("crl", policy_kwargs={"sampling_temperature": 0.0})


def test_batch_of_one_is_refused():
    with pytest.raises(ValueError, match="at least 2"):
        small_model("crl", batch_size=1)


@pytest.mark.slow
def test_learns_point_mass():
    model = ContrastiveRL("MultiInputPolicy", POINT_MASS, seed=0).learn(8000)
    distances = evaluate_final_distance(model, make_vec_env(POINT_MASS, n_envs=5, seed=100), n_episodes=50)["distance"]
    assert distances.mean() < 0.6, distances.mean()  # a random policy ends about 1.05 away
