"""GCSLNF beyond the conventions every algorithm keeps (tests/test_conventions.py): its policies, its
distance through save/load, its logger keys, its batch composition and its evaluation helper."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf import GCSLNF, evaluate_final_distance
from sb3_gcslnf.gcslnf import ContinuousGCSLNFPolicy, DiscreteGCSLNFPolicy
from tests.algorithm_checks import POINT_MASS, action_scores, last_logged_row, observations, parameters, small_model
from tests.goal_envs import ContinuousPointEnv


@pytest.fixture(scope="module")
def trained() -> GCSLNF:
    return small_model("gcslnf").learn(300)


def test_multi_input_policy_resolves_by_action_space():
    assert isinstance(small_model("gcslnf").policy, DiscreteGCSLNFPolicy)
    assert isinstance(small_model("gcslnf", "box").policy, ContinuousGCSLNFPolicy)


def test_training_changes_q_and_the_distance_and_predict_is_greedy(trained):
    fresh = small_model("gcslnf")
    for network in ("policy", "distance"):
        before, after = (getattr(m, network).state_dict() for m in (fresh, trained))
        assert any(not th.equal(before[key], after[key]) for key in before), network
    obs = observations()
    np.testing.assert_array_equal(trained.predict(obs, deterministic=True)[0], action_scores(trained, obs).argmax(axis=1))


def test_the_distance_and_the_ablation_weights_survive_save_load(trained, tmp_path):
    trained.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model")
    obs = observations()
    np.testing.assert_array_equal(
        trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"]),
        loaded.predict_proximity(obs["achieved_goal"], obs["desired_goal"]),
    )
    assert (loaded.alpha, loaded.beta_plus, loaded.beta_original) == (trained.alpha, trained.beta_plus, trained.beta_original)
    assert loaded.distance.threshold == trained.distance.threshold
    assert set(loaded.distance.optimizer.state_dict()["state"]) == set(trained.distance.optimizer.state_dict()["state"])


def test_logger_records_the_paper_losses(tmp_path):
    row = last_logged_row(small_model("gcslnf"), 300, tmp_path)
    for key in ("train/loss_plus", "train/loss_original", "train/loss_distance", "train/original_fraction"):
        assert row[key] > 0, key
    plus, original = row["train/loss_plus"], row["train/loss_original"]
    assert row["train/original_fraction"] == pytest.approx(original / (original + plus), rel=0.3)
    assert 0 < row["train/original_fraction"] < 1


def test_continuous_actions_train_the_actor_against_the_critic(tmp_path):
    model = small_model("gcslnf", "box")
    actor_before = [p.detach().clone() for p in model.policy.actor.parameters()]
    row = last_logged_row(model, 200, tmp_path)
    assert -1 < row["train/actor_loss"] < 0  # -mean sigmoid(Q(pi(s, g), s, g)), eq. 11
    assert any(not th.equal(a, b) for a, b in zip(actor_before, model.policy.actor.parameters(), strict=True))


@pytest.mark.parametrize("kind", ["discrete", "box"])
def test_a_batch_of_one_trains_on_one_row_of_each_kind(kind):
    model = small_model("gcslnf", kind, batch_size=1).learn(150)
    assert model._n_updates > 0 and all(np.all(np.isfinite(p)) for p in parameters(model))


def test_vectorised_envs_fill_episodes_per_column():
    env = make_vec_env(POINT_MASS, n_envs=3, seed=0)
    model = small_model("gcslnf", env=env).learn(50 * 3 * 2 + 3)
    assert model.replay_buffer.n_finished_episodes == 2 * 3
    assert model._n_updates > 0


def test_predict_proximity_is_a_probability_per_pair(trained):
    obs = observations(10)
    proximity = trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"])
    assert proximity.shape == (10,) and np.all((proximity > 0) & (proximity < 1))
    with pytest.raises(ValueError, match="as many goals"):
        trained.predict_proximity(obs["achieved_goal"], obs["desired_goal"][:3])


def test_evaluate_final_distance_reports_every_distance_key(trained):
    results = evaluate_final_distance(trained, make_vec_env(POINT_MASS, n_envs=2, seed=0), n_episodes=5)
    assert set(results) == {"distance", "is_success"}
    assert results["distance"].shape == (5,) and np.all(results["distance"] >= 0)


def test_building_a_model_leaves_torch_settings_alone():
    threads = th.get_num_threads()
    th.set_num_threads(threads + 1)
    try:
        GCSLNF("MultiInputPolicy", gym.make(POINT_MASS), policy_kwargs=dict(net_arch=[8]))
        GCSLNF("MultiInputPolicy", ContinuousPointEnv(), policy_kwargs=dict(net_arch=[8]))
        assert th.get_num_threads() == threads + 1
    finally:
        th.set_num_threads(threads)


def test_compiled_networks_give_the_eager_losses_and_load_back(tmp_path):
    eager = small_model("gcslnf", seed=5).learn(100)
    compiled = small_model("gcslnf", seed=5, compile_mode="default")
    assert compiled.policy.q_net._compiled_call_impl is not None and compiled.distance.net._compiled_call_impl is not None
    compiled.set_parameters(eager.get_parameters())  # the same networks and Adam moments
    compiled.replay_buffer = eager.replay_buffer
    logs = []
    for model in (eager, compiled):
        np.random.seed(0)
        logs.append(model._gradient_step(32))  # the same batch through eager and compiled networks
    for key in ("loss_plus", "loss_original", "loss_distance"):
        assert logs[1][key] == pytest.approx(logs[0][key], rel=1e-5), key
    compiled.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model")  # compiles again, from the same state dict keys
    assert loaded.compile_mode == "default" and loaded.policy.q_net._compiled_call_impl is not None
    obs = observations()
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], compiled.predict(obs, deterministic=True)[0])


def test_distance_interval_steps_the_distance_once_every_k_steps_of_q():
    model = small_model("gcslnf", distance_interval=3).learn(150)
    for step in range(4):
        distance, q = (
            [p.detach().clone() for p in model.distance.parameters()],
            [p.detach().clone() for p in model.policy.parameters()],
        )
        trains_distance = model._n_updates % 3 == 0
        model.train(gradient_steps=1, batch_size=model.batch_size)
        assert any(not th.equal(a, b) for a, b in zip(q, model.policy.parameters(), strict=True)), step
        moved = any(not th.equal(a, b) for a, b in zip(distance, model.distance.parameters(), strict=True))
        assert moved == trains_distance, step
    with pytest.raises(ValueError, match="distance_interval"):
        small_model("gcslnf", distance_interval=0)


@pytest.mark.parametrize(("fraction", "n_original"), [(0.5, 5), (0.25, 2)])
def test_original_batch_fraction_and_future_discount_reach_the_samplers(fraction, n_original):
    model = small_model("gcslnf", batch_size=10, original_batch_fraction=fraction, future_discount=0.7).learn(100)
    buffer, calls = model.replay_buffer, {}

    def spy(name):
        sampler = getattr(buffer, name)

        def recording(size, *args):
            calls[name] = (size, *args)
            return sampler(size, *args)

        return recording

    for name in ("sample_hindsight", "sample_original"):
        setattr(buffer, name, spy(name))
    model.train(gradient_steps=1, batch_size=model.batch_size)
    assert calls["sample_original"][0] == n_original
    assert calls["sample_hindsight"][0] == 10 - n_original and calls["sample_hindsight"][-1] == 0.7
    for bad in ({"original_batch_fraction": 1.0}, {"future_discount": 0.0}, {"future_discount": "uniform"}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            small_model("gcslnf", **bad)


def test_auto_hindsight_offsets_are_geometric_for_discrete_and_uniform_for_box_actions(tmp_path):
    assert GCSLNF("MultiInputPolicy", POINT_MASS).future_discount == 0.9
    continuous = GCSLNF("MultiInputPolicy", ContinuousPointEnv())
    assert continuous.future_discount is None
    assert GCSLNF("MultiInputPolicy", ContinuousPointEnv(), future_discount=0.8).future_discount == 0.8
    continuous.save(tmp_path / "model")
    assert GCSLNF.load(tmp_path / "model").future_discount is None  # saved resolved


def test_pairs_per_step_and_term_weights_of_the_learned_distance():
    model = small_model("gcslnf", distance_kwargs={"pairs_per_step": 30, "term_weights": (1.0, 2.0, 0.5)}).learn(100)
    assert model.distance.sample(model.replay_buffer, model.batch_size).anchors.shape[0] == 10
    assert model.distance.term_weights == (1.0, 2.0, 0.5)
    assert small_model("gcslnf").distance.sample(model.replay_buffer, 12).anchors.shape[0] == 4  # the batch size's
    for bad in ({"pairs_per_step": 2}, {"term_weights": (1.0, -1.0, 1.0)}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            small_model("gcslnf", distance_kwargs=bad)
