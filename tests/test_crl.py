"""ContrastiveRL (Contrastive GCRL, paper appendix A): losses by hand, the critic's factorisation, SB3 conventions."""

from __future__ import annotations

import csv
import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure

from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.crl import ContinuousContrastivePolicy, ContrastiveRL, DiscreteContrastivePolicy
from sb3_gcslnf.crl.losses import actor_loss, binary_nce_loss, logits_accuracy
from tests.goal_envs import ContinuousPointEnv

POINT_MASS = "sb3_gcslnf/PointMass-v0"
SMALL = dict(batch_size=32, policy_kwargs=dict(net_arch=[32, 32], representation_dim=8))


def small_model(env=POINT_MASS, **kwargs) -> ContrastiveRL:
    return ContrastiveRL("MultiInputPolicy", env, seed=kwargs.pop("seed", 0), **{**SMALL, **kwargs})


def parameters(model: ContrastiveRL) -> list[np.ndarray]:
    return [p.detach().cpu().numpy().copy() for p in model.policy.parameters()]


def observations(n: int = 16, seed: int = 1) -> dict[str, np.ndarray]:
    goals = np.random.default_rng(seed).uniform(-1, 1, size=(2, n, 2)).astype(np.float32)
    return {"observation": goals[0], "achieved_goal": goals[0], "desired_goal": goals[1]}


def as_tensors(obs: dict[str, np.ndarray]) -> dict[str, th.Tensor]:
    return {key: th.as_tensor(value) for key, value in obs.items()}


@pytest.fixture(scope="module")
def discrete() -> ContrastiveRL:
    return small_model().learn(250)


@pytest.fixture(scope="module")
def continuous() -> ContrastiveRL:
    return small_model(ContinuousPointEnv(action_scale=2.0)).learn(150)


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
    model = small_model(ContinuousPointEnv())
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(100, log_interval=1)
    with open(tmp_path / "progress.csv") as handle:
        last = list(csv.DictReader(handle))[-1]
    assert float(last["train/critic_loss"]) > 0
    assert 0 <= float(last["train/logits_accuracy"]) <= 1
    assert last["train/actor_loss"] != ""


def test_same_seed_gives_identical_parameters():
    first, second = small_model(seed=3).learn(150), small_model(seed=3).learn(150)
    for a, b in zip(parameters(first), parameters(second)):
        np.testing.assert_array_equal(a, b)
    assert any(not np.array_equal(a, b) for a, b in zip(parameters(first), parameters(small_model(seed=4).learn(150))))


@pytest.mark.parametrize("kind", ["discrete", "continuous"])
@pytest.mark.parametrize("with_env", [True, False])
def test_save_load_round_trip(request, tmp_path, kind, with_env):
    model = request.getfixturevalue(kind)
    model.save(tmp_path / "model")
    env = (gym.make(POINT_MASS) if kind == "discrete" else ContinuousPointEnv(action_scale=2.0)) if with_env else None
    loaded = ContrastiveRL.load(tmp_path / "model", env=env)
    for a, b in zip(parameters(model), parameters(loaded)):
        np.testing.assert_array_equal(a, b)
    obs = observations()
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert loaded.policy.representation_dim == 8
    for name in model.policy.optimizer_names:
        saved, restored = (getattr(m.policy, name).state_dict()["state"] for m in (model, loaded))
        assert saved.keys() == restored.keys() and len(saved) > 0
        for key in saved:
            th.testing.assert_close(saved[key]["exp_avg"], restored[key]["exp_avg"])


def test_batch_of_one_is_refused():
    with pytest.raises(ValueError, match="at least 2"):
        small_model(batch_size=1)


@pytest.mark.slow
def test_learns_point_mass():
    model = ContrastiveRL("MultiInputPolicy", POINT_MASS, seed=0).learn(8000)
    distances = evaluate_final_distance(model, make_vec_env(POINT_MASS, n_envs=5, seed=100), n_episodes=50)["distance"]
    assert distances.mean() < 0.6, distances.mean()  # a random policy ends about 1.05 away
