"""The options of GCSL-NF's continuous variant (eq. 10-11) that the paper leaves open: the actor's update rate,
a target actor, random negatives beside the actor's action and exploration noise (each off by default), the
actor's bound, and inputs scaled by running statistics (on by default where a space is unbounded)."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.noise import NormalActionNoise

from sb3_gcslnf import GCSLNF
from tests.algorithm_checks import CONTINUOUS_HORIZON, observations, small_model
from tests.goal_envs import ContinuousPointEnv


def tensors(module: th.nn.Module) -> list[th.Tensor]:
    return [p.detach().clone() for p in module.parameters()]


def actor_inputs(policy, hindsight, original) -> th.Tensor:
    """concat(s, g) of the hindsight rows, then the original-goal rows, as the actor's step sees them."""
    return policy.state_goal(
        th.cat([hindsight.observations, original.observations]), th.cat([hindsight.goals, original.desired_goals])
    )


def changed(before: list[th.Tensor], module: th.nn.Module) -> bool:
    return any(not th.equal(a, b) for a, b in zip(before, module.parameters(), strict=True))


@pytest.mark.parametrize("option", [{"policy_delay": 2}, {"tau": 0.5}, {"action_noise": NormalActionNoise(0, 1)}])
def test_the_box_only_options_are_refused_for_discrete_actions(option):
    with pytest.raises(ValueError, match=f"{next(iter(option))}: only for Box actions"):
        small_model("gcslnf", **option)


@pytest.mark.parametrize("algo", ["gcslnf", "crl"])
def test_action_noise_of_another_shape_than_the_actions_is_refused(algo):
    with pytest.raises(ValueError, match=r"action_noise has shape \(4,\), the actions \(2,\)"):
        small_model(algo, "box", action_noise=NormalActionNoise(np.zeros(4), np.ones(4)))


@pytest.mark.parametrize("option", [{"policy_delay": 0}, {"tau": 0.0}, {"tau": 1.5}])
def test_out_of_range_options_are_refused(option):
    with pytest.raises(ValueError, match=next(iter(option))):
        small_model("gcslnf", "box", **option)


def test_policy_delay_steps_the_actor_once_every_k_steps_of_q():
    model = small_model("gcslnf", "box", policy_delay=2).learn(150)
    for step in range(4):
        actor, critic = tensors(model.policy.actor), tensors(model.policy.q_net)
        moves_actor = model._n_updates % 2 == 0
        model.train(gradient_steps=1, batch_size=model.batch_size)
        assert changed(critic, model.policy.q_net), step
        assert changed(actor, model.policy.actor) == moves_actor, step


def test_the_target_actor_is_the_actor_by_default_and_a_polyak_average_with_tau():
    default = small_model("gcslnf", "box").learn(150)
    for target, actor in zip(default.policy.actor_target.parameters(), default.policy.actor.parameters(), strict=True):
        assert th.equal(target, actor)
    model = small_model("gcslnf", "box", tau=0.25).learn(150)
    target_before = tensors(model.policy.actor_target)
    model.train(gradient_steps=1, batch_size=model.batch_size)
    for old, new, actor in zip(
        target_before, model.policy.actor_target.parameters(), model.policy.actor.parameters(), strict=True
    ):
        th.testing.assert_close(new, 0.75 * old + 0.25 * actor)
    assert not any(p.requires_grad for p in model.policy.actor_target.parameters())


def test_random_negatives_join_the_actors_action_in_eq_10():
    model = small_model("gcslnf", "box", policy_kwargs={"net_arch": [16], "random_negatives": 3}).learn(150)
    hindsight = model.replay_buffer.sample_hindsight(8)
    original = model.replay_buffer.sample_original(8)
    with th.no_grad():
        logits = model.policy.feedback_logits(hindsight, original)
        state_goal = model.policy.state_goal(hindsight.observations, hindsight.goals)
        actor_logits = model.policy.q_logits(state_goal, model.policy.actor_target(state_goal))
    assert logits.hindsight_negatives.shape == (8, 4)
    th.testing.assert_close(logits.hindsight_negatives[:, 0], actor_logits)  # the first negative is the actor's
    assert not th.allclose(logits.hindsight_negatives[:, 1], actor_logits)


# eq. 11's added terms: option -> its term from the actor's actions on the rows (hindsight, then original) and the batch
PENALTIES = {
    "action_l2": lambda actions, hindsight: actions.square().mean(),
    "imitation_l2": lambda actions, hindsight: (actions[:8] - hindsight.actions).square().mean(),  # hindsight rows only
}


@pytest.mark.parametrize("option", PENALTIES)
def test_a_penalty_adds_its_weight_times_its_term_to_eq_11_and_is_saved(option, tmp_path):
    model = small_model("gcslnf", "box", policy_kwargs={"net_arch": [16], option: 0.5}).learn(150)
    hindsight, original = model.replay_buffer.sample_hindsight(8), model.replay_buffer.sample_original(8)
    policy = model.policy
    with th.no_grad():
        state_goal = actor_inputs(policy, hindsight, original)
        actions = policy.actor(state_goal)
        q = th.sigmoid(policy.q_logits(state_goal, actions))
        expected = -q.mean() + 0.5 * PENALTIES[option](actions, hindsight)
    assert policy.actor_step(hindsight, original)["actor_loss"] == pytest.approx(expected.item(), rel=1e-5)
    model.save(tmp_path / "model")
    assert getattr(GCSLNF.load(tmp_path / "model").policy, option) == 0.5
    with pytest.raises(ValueError, match=f"{option} must be a number >= 0"):
        small_model("gcslnf", "box", policy_kwargs={option: -1.0})


@pytest.mark.parametrize("action_l2", [-1.0, float("nan"), "1"])
def test_a_bad_action_l2_is_refused(action_l2):
    with pytest.raises(ValueError, match="action_l2"):
        small_model("gcslnf", "box", policy_kwargs={"action_l2": action_l2})


@pytest.mark.parametrize("noise", [None, NormalActionNoise(np.zeros(2), 0.5 * np.ones(2))])
def test_action_noise_moves_the_collected_actions_off_the_actor(noise):
    model = small_model("gcslnf", "box", action_noise=noise, train_freq=100)  # collects 100 steps before the first update
    collecting_actor = copy.deepcopy(model.policy.actor)
    model.learn(100)
    buffer = model.replay_buffer
    with th.no_grad():
        state_goal = model.policy.state_goal(
            *(th.as_tensor(buffer.observations[key][:100, 0]) for key in ("observation", "desired_goal"))
        )
        acted = collecting_actor(state_goal).numpy()  # in [-1, 1], as the buffer stores actions
    assert np.allclose(buffer.actions[:100, 0], acted, atol=1e-5) == (noise is None)


def test_the_options_survive_save_load(tmp_path):
    model = small_model(
        "gcslnf", "box", policy_delay=3, tau=0.5, policy_kwargs={"net_arch": [16], "random_negatives": 2, "action_l2": 0.5}
    )
    model.learn(150).save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model")
    assert (loaded.policy_delay, loaded.tau, loaded.policy.random_negatives, loaded.policy.action_l2) == (3, 0.5, 2, 0.5)
    for target, saved in zip(loaded.policy.actor_target.parameters(), model.policy.actor_target.parameters(), strict=True):
        assert th.equal(target, saved)


def test_the_running_normalizer_keeps_the_mean_and_std_of_every_row_and_clips():
    from sb3_gcslnf.common.normalization import RunningNormalizer

    rows = th.as_tensor(np.random.default_rng(0).normal(3.0, 2.0, size=(300, 2)), dtype=th.float32)
    normalizer = RunningNormalizer(2, clip=5.0)
    assert th.equal(normalizer(rows), rows)  # the identity before any data
    for chunk in rows.split(70):
        normalizer.update(chunk)
    expected = (rows.double() - rows.double().mean(0)) / rows.double().std(0, unbiased=False)
    assert th.allclose(normalizer(rows).double(), expected.clamp(-5, 5), atol=1e-5)
    assert normalizer(th.full((1, 2), 1e6)).max().item() == 5.0


def test_normalized_inputs_reach_every_network_and_survive_save_load(tmp_path):
    options = {"policy_kwargs": {"net_arch": [16], "normalize_inputs": True},
               "distance_kwargs": {"net_arch": [16], "normalize_inputs": True}}  # fmt: skip
    model = small_model("gcslnf", "box", **options).learn(200)
    policy, distance = model.policy, model.distance
    assert policy.observation_normalizer.count > 0 and distance.input_normalizer.count > 0
    observation = {key: np.zeros((4, 2), np.float32) for key in ("observation", "achieved_goal", "desired_goal")}
    with th.no_grad():
        raw = policy.actor(policy_input := th.zeros(4, 4)).numpy()
        normalised = policy.actor(policy.state_goal(th.zeros(4, 2), th.zeros(4, 2))).numpy()
    assert not np.allclose(raw, normalised) and policy_input.shape == (4, 4)  # the actor sees normalised inputs
    model.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model")
    np.testing.assert_array_equal(loaded.predict(observation, deterministic=True)[0], model.predict(observation, True)[0])
    assert th.equal(loaded.distance.input_normalizer.mean, distance.input_normalizer.mean)


def unbounded_point_env(observation_only: bool = False) -> ContinuousPointEnv:
    """The continuous point with the spaces of Fetch: infinite bounds (the observation's only, or every key's)."""
    env = ContinuousPointEnv(horizon=CONTINUOUS_HORIZON, action_scale=2.0)
    unbounded = spaces.Box(-np.inf, np.inf, shape=(2,), dtype=np.float32)
    keys = ("observation",) if observation_only else ("observation", "achieved_goal", "desired_goal")
    env.observation_space = spaces.Dict({**env.observation_space.spaces, **dict.fromkeys(keys, unbounded)})
    return env


@pytest.mark.parametrize("observation_only", [True, False])
def test_inputs_of_an_unbounded_space_are_normalised_by_default(observation_only):
    model = small_model("gcslnf", "box", env=unbounded_point_env(observation_only))
    assert model.policy.normalize_inputs and model.distance.normalize_inputs


def test_inputs_of_bounded_spaces_are_not_normalised_and_given_kwargs_win():
    bounded = small_model("gcslnf", "box")
    assert not bounded.policy.normalize_inputs and not bounded.distance.normalize_inputs
    options = {"policy_kwargs": {"net_arch": [16], "normalize_inputs": False}, "distance_kwargs": {"normalize_inputs": False}}
    raw = small_model("gcslnf", "box", env=unbounded_point_env(), **options)
    assert not raw.policy.normalize_inputs and not raw.distance.normalize_inputs
    simclr = small_model("gcslnf", "box", env=unbounded_point_env(), distance_class="simclr_tt", distance_kwargs={})
    assert simclr.policy.normalize_inputs and "normalize_inputs" not in simclr.distance_kwargs  # takes no such option


def test_the_default_normalisation_trains_as_the_same_options_given_explicitly():
    given = {"policy_kwargs": {"net_arch": [32, 32], "normalize_inputs": True},
             "distance_kwargs": {"net_arch": [32, 32], "normalize_inputs": True}}  # fmt: skip
    by_default, explicit = (
        small_model("gcslnf", "box", env=unbounded_point_env(), **kwargs).learn(200) for kwargs in ({}, given)
    )
    observation = observations(4)
    np.testing.assert_array_equal(by_default.predict(observation, True)[0], explicit.predict(observation, True)[0])
    assert th.equal(by_default.distance.input_normalizer.mean, explicit.distance.input_normalizer.mean)


def test_a_model_saved_before_the_default_loads_with_raw_inputs(tmp_path):
    raw = {"policy_kwargs": {"net_arch": [16], "normalize_inputs": False}, "distance_kwargs": {"normalize_inputs": False}}
    model = small_model("gcslnf", "box", env=unbounded_point_env(), **raw).learn(150)
    del model.policy_kwargs["normalize_inputs"], model.distance_kwargs["normalize_inputs"]  # as 0.2.0 saved them
    model.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model", env=unbounded_point_env())
    assert not loaded.policy.normalize_inputs and not loaded.distance.normalize_inputs
    observation = observations(4)
    np.testing.assert_array_equal(loaded.predict(observation, True)[0], model.predict(observation, True)[0])


def test_pre_tanh_l2_adds_the_mean_squared_pre_activation_to_eq_11():
    model = small_model("gcslnf", "box", policy_kwargs={"net_arch": [16], "pre_tanh_l2": 0.5}).learn(150)
    hindsight, original = model.replay_buffer.sample_hindsight(8), model.replay_buffer.sample_original(8)
    policy = model.policy
    with th.no_grad():
        state_goal = actor_inputs(policy, hindsight, original)
        pre_activation = policy.actor[:-1](state_goal)
        q = th.sigmoid(policy.q_logits(state_goal, th.tanh(pre_activation)))
        expected = -q.mean() + 0.5 * pre_activation.square().mean()
    logs = policy.actor_step(hindsight, original)
    assert logs["actor_loss"] == pytest.approx(expected.item(), rel=1e-5)
    assert logs["actor_pre_activation"] == pytest.approx(pre_activation.abs().mean().item(), rel=1e-5)
    assert logs["actor_saturation"] == pytest.approx((th.tanh(pre_activation).abs() > 0.99).float().mean().item())


def test_a_clipped_actor_acts_inside_the_bounds_and_logs_the_instruments():
    model = small_model("gcslnf", "box", policy_kwargs={"net_arch": [16], "actor_bound": "clip"}).learn(200)
    assert isinstance(model.policy.actor[-1], th.nn.Hardtanh)
    assert {"actor_saturation", "actor_pre_activation"} <= set(model.last_train_means)
    actions = model.predict({key: np.random.default_rng(0).uniform(-1, 1, (64, 2)).astype(np.float32)
                             for key in ("observation", "achieved_goal", "desired_goal")}, deterministic=True)[0]  # fmt: skip
    space = model.action_space
    assert np.all((actions >= space.low) & (actions <= space.high))  # [-1, 1] rescaled to the env's bounds
    with pytest.raises(ValueError, match="actor_bound must be one of"):
        small_model("gcslnf", "box", policy_kwargs={"actor_bound": "sigmoid"})
