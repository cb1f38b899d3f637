"""The HER baselines' factories at their edges: TQC's entropy coefficient, the caller's dicts left as given, the
models' ``predict`` and ``learn`` refusing what SB3 would act on silently (NaN goals, ``learn(-5)``), their files
still SB3's own, and SB3's own classes warning when they save a model whose learned reward p_phi they drop."""

from __future__ import annotations

import base64
import copy
import json
import warnings
import zipfile

import gymnasium as gym
import numpy as np
import pytest
from sb3_contrib import TQC
from stable_baselines3 import DDPG, DQN, SAC

from sb3_gcslnf.her import (
    LearnedRewardHerReplayBuffer,
    LearnedRewardSAC,
    make_her_ddpg,
    make_her_ddpg_learned_reward,
    make_her_dqn,
    make_her_dqn_learned_reward,
    make_her_dqn_tuned,
    make_her_tqc,
)
from tests.algorithm_checks import POINT_MASS

CAR = "sb3_gcslnf/CarPointMass-v0"
#: factory -> (the SB3 class it builds an instance of, the env it takes)
FACTORIES = {
    make_her_dqn: (DQN, POINT_MASS),
    make_her_dqn_tuned: (DQN, POINT_MASS),
    make_her_dqn_learned_reward: (DQN, POINT_MASS),
    make_her_ddpg: (DDPG, CAR),
    make_her_ddpg_learned_reward: (DDPG, CAR),
    make_her_tqc: (TQC, CAR),
}
KEYS = ("observation", "achieved_goal", "desired_goal")


def small(**kwargs):
    """Small networks and buffers, learning after one episode."""
    return dict(policy_kwargs=dict(net_arch=[8]), buffer_size=1000, batch_size=16, learning_starts=50, seed=0, **kwargs)


def build(factory, **kwargs):
    return factory(gym.make(FACTORIES[factory][1], reward_type="l2"), **small(**kwargs))


@pytest.mark.parametrize("value", [-1, -0.5, float("nan"), float("inf"), "autox", "auto_-1", "auto_0", "auto_nan", "0.1"])
def test_tqc_refuses_a_negative_or_non_finite_entropy_coefficient(value):
    with pytest.raises(ValueError, match=r"TQC: ent_coef must be a finite real number >= 0, \"auto\" or \"auto_<initial"):
        build(make_her_tqc, ent_coef=value)


@pytest.mark.parametrize("value", ["auto", "auto_0.1", 0.0, 0.05])
def test_tqc_takes_sb3s_entropy_coefficients(value):
    model = build(make_her_tqc, ent_coef=value)
    assert model.ent_coef == value


@pytest.mark.parametrize("factory", FACTORIES)
def test_every_factory_leaves_the_callers_dicts_as_given(factory):
    policy_kwargs, buffer_kwargs = dict(net_arch=[8]), dict(n_sampled_goal=2)
    before = copy.deepcopy((policy_kwargs, buffer_kwargs))
    model = factory(gym.make(FACTORIES[factory][1], reward_type="l2"), policy_kwargs=policy_kwargs,
                    replay_buffer_kwargs=buffer_kwargs, buffer_size=1000)  # fmt: skip
    assert (policy_kwargs, buffer_kwargs) == before  # SB3's DDPG adds n_critics, TQC use_sde
    assert model.policy_kwargs is not policy_kwargs and model.policy_kwargs["net_arch"] is not policy_kwargs["net_arch"]


@pytest.mark.parametrize("factory", FACTORIES)
def test_predict_refuses_nan_or_inf_in_any_key_naming_it(factory):
    model = build(factory, **({"exploration_initial_eps": 1.0} if FACTORIES[factory][0] is DQN else {}))
    observation = gym.make(FACTORIES[factory][1]).reset(seed=0)[0]
    for key in KEYS:
        for bad in (np.nan, np.inf):
            broken = {**observation, key: np.full_like(observation[key], bad)}
            for deterministic in (False, True):  # DQN's epsilon-greedy branch answers without the network
                with pytest.raises(ValueError, match=rf"observation key '{key}' contains NaN or inf"):
                    model.predict(broken, deterministic=deterministic)
    assert model.predict(observation)[0].shape == model.action_space.shape


@pytest.mark.parametrize("factory", FACTORIES)
def test_learn_refuses_a_budget_that_is_not_an_integer_of_at_least_one(factory):
    model = build(factory)
    for budget in (-5, 0, 2.5, "10", None):
        with pytest.raises(ValueError, match=rf"\.learn: total_timesteps must be an integer >= 1, got {budget!r}"):
            model.learn(budget)
    assert model.num_timesteps == 0
    model.learn(np.int64(4))  # numpy's integers are integers
    assert model.num_timesteps == 4


@pytest.mark.parametrize("factory", [make_her_dqn, make_her_ddpg, make_her_tqc])
def test_the_models_are_sb3s_and_their_files_load_as_sb3s(factory, tmp_path):
    model_class, env_id = FACTORIES[factory]
    model = build(factory).learn(60)
    assert isinstance(model, model_class) and type(model).__name__ == model_class.__name__
    model.save(tmp_path / "model")
    with zipfile.ZipFile(tmp_path / "model.zip") as archive:
        data = json.loads(archive.read("data"))
    pickled = [base64.b64decode(v[":serialized:"]) for v in data.values() if isinstance(v, dict) and ":serialized:" in v]
    assert pickled and not any(b"sb3_gcslnf" in item for item in pickled)  # no class of this package: SB3 alone reads it
    loaded = model_class.load(tmp_path / "model", env=gym.make(env_id, reward_type="l2"))
    assert type(loaded) is model_class
    observation = gym.make(env_id).reset(seed=1)[0]
    np.testing.assert_array_equal(model.predict(observation, deterministic=True)[0],
                                  loaded.predict(observation, deterministic=True)[0])  # fmt: skip


def saving_warnings(model, path) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.save(path)
    return [str(warning.message) for warning in caught if "p_phi" in str(warning.message)]


@pytest.mark.parametrize(("model_class", "env_id", "saving"), [(DQN, POINT_MASS, "LearnedRewardDQN"),
                                                               (SAC, CAR, "LearnedRewardSAC")])  # fmt: skip
def test_sb3s_own_classes_warn_on_save_that_p_phi_is_lost_naming_the_saving_class(model_class, env_id, saving, tmp_path):
    model = model_class("MultiInputPolicy", gym.make(env_id), replay_buffer_class=LearnedRewardHerReplayBuffer,
                        **small(replay_buffer_kwargs=dict(distance_kwargs=dict(net_arch=[8]))))  # fmt: skip
    (message,) = saving_warnings(model, tmp_path / "model")
    assert f"{model_class.__name__}.save does not save p_phi" in message and f"sb3_gcslnf.her.{saving}" in message
    reloaded = model_class.load(tmp_path / "model", env=gym.make(env_id))
    assert len(saving_warnings(reloaded, tmp_path / "again")) == 1  # still without p_phi


def test_the_classes_that_save_p_phi_do_not_warn(tmp_path):
    dqn = make_her_dqn_learned_reward(gym.make(POINT_MASS), **small())
    sac = LearnedRewardSAC("MultiInputPolicy", gym.make(CAR), replay_buffer_class=LearnedRewardHerReplayBuffer, **small())
    assert saving_warnings(dqn, tmp_path / "dqn") == [] and saving_warnings(sac, tmp_path / "sac") == []
    assert "replay_buffer.distance" in dqn.get_parameters()
