"""The rl-zoo3 files: current with the registries, and every entry builds the model it describes through
rl-zoo3's own ExperimentManager; the Optuna samplers, converters and objective."""

from __future__ import annotations

import argparse
import dataclasses
import functools
import inspect
from pathlib import Path

import numpy as np
import optuna
import pytest
import rl_zoo3
import yaml
from rl_zoo3.exp_manager import ExperimentManager
from stable_baselines3 import HerReplayBuffer
from stable_baselines3.common.env_util import make_vec_env

from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS
from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH
from sb3_gcslnf.her import (
    LearnedRewardHerReplayBuffer,
    her_ddpg_kwargs,
    her_ddpg_learned_reward_kwargs,
    her_dqn_kwargs,
    her_dqn_learned_reward_kwargs,
    her_dqn_tuned_kwargs,
    her_tqc_kwargs,
    her_tqc_reach_kwargs,
)
from sb3_gcslnf.her.her import TQC_ENTRIES
from sb3_gcslnf.her.learned_reward_models import SAVING_P_PHI
from sb3_gcslnf.zoo import register_with_zoo
from sb3_gcslnf.zoo.hyperparams import (
    HER_SETTINGS,
    LISTED,
    action_space_of,
    file_text,
    first_row,
    her_helper,
    package_settings,
)
from sb3_gcslnf.zoo.launcher import HYPERPARAMS
from sb3_gcslnf.zoo.objective import FinalDistanceTrialEvalCallback
from sb3_gcslnf.zoo.samplers import CONVERTERS, SAMPLERS
from tests.algorithm_checks import POINT_MASS, small_model

ENTRIES = [(name, env_id) for name in ALGORITHMS for env_id in yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text())]
# the HER baselines' helpers: T -> their settings (DDPG's noise for 4 action dimensions)
HELPERS = {"her_dqn": her_dqn_kwargs, "her_ddpg": functools.partial(her_ddpg_kwargs, 4), "her_dqn_tuned": her_dqn_tuned_kwargs,
           "her_tqc": her_tqc_kwargs, "her_dqn_learned": her_dqn_learned_reward_kwargs,
           "her_ddpg_learned": functools.partial(her_ddpg_learned_reward_kwargs, 4)}  # fmt: skip
# the extra columns' rl-zoo3 entries: helper -> rl-zoo3's file, its entry
RL_ZOO3_SOURCES = {her_dqn_tuned_kwargs: ("dqn.yml", "LunarLander-v3"), her_tqc_kwargs: ("tqc.yml", "FetchPush-v1"),
                   her_tqc_reach_kwargs: ("tqc.yml", "FetchReach-v1")}  # fmt: skip


@pytest.fixture(scope="module", autouse=True)
def zoo():
    register_with_zoo()


@pytest.mark.parametrize("name", ALGORITHMS)
def test_each_file_is_what_the_registries_generate(name):
    assert (HYPERPARAMS / f"{name}.yml").read_text() == file_text(name), "run python -m sb3_gcslnf.zoo.hyperparams"


@pytest.mark.parametrize("name", ALGORITHMS)
def test_each_file_covers_every_env_of_its_action_type(name):
    settings = yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text())
    expected = [env_id for env_id in ENVIRONMENTS if ALGORITHMS[name].supports(action_space_of(env_id))]
    assert expected  # every algorithm has an env
    assert list(settings) == expected
    for entry in settings.values():
        assert entry["monitor_kwargs"] == "dict(info_keywords=('is_success', 'distance'))"


@pytest.mark.parametrize("name, env_id", ENTRIES, ids=[f"{n}-{e.split('/')[1]}" for n, e in ENTRIES])
def test_every_entry_builds_its_model_in_rl_zoo3(name, env_id, tmp_path):
    if ENVIRONMENTS[env_id].extra:
        pytest.importorskip("gymnasium_robotics")
    config = str(HYPERPARAMS / f"{name}.yml")
    manager = ExperimentManager(argparse.Namespace(), name, env_id, str(tmp_path), n_timesteps=1, verbose=0, config=config)
    model, _ = manager.setup_experiment()
    registered = ALGORITHMS[name].model_class
    assert type(model) is SAVING_P_PHI.get(registered, registered)  # SB3's classes as those that save p_phi
    settings = yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text())[env_id]
    structured = ("learning_rate", "train_freq", "future_discount", "distance_class", "distance_kwargs")  # resolved or text
    described = [key for key in LISTED if key not in structured]
    described += ["target_update_interval", "exploration_fraction", "exploration_final_eps"]  # the HER baselines'
    for key in (key for key in described if key in settings):
        assert getattr(model, key) == settings[key], key
    assert model.lr_schedule(1.0) == settings["learning_rate"]  # rl-zoo3 makes it a ConstantSchedule
    helper = her_helper(name, env_id)[0] if name in HELPERS else None
    policy_kwargs = (
        helper(ENVIRONMENTS[env_id].max_episode_steps)["policy_kwargs"] if helper else {"net_arch": DEFAULT_NET_ARCH}
    )
    assert (model.get_vec_normalize_env() is not None) == settings.get("normalize", False)  # rl-zoo3 wraps the env
    assert {key: model.policy_kwargs[key] for key in policy_kwargs} == policy_kwargs
    if helper:
        assert isinstance(model.replay_buffer, HerReplayBuffer) and model.replay_buffer.n_sampled_goal == 4
        learned = helper(ENVIRONMENTS[env_id].max_episode_steps)["replay_buffer_class"] is LearnedRewardHerReplayBuffer
        assert isinstance(model.replay_buffer, LearnedRewardHerReplayBuffer) == learned
    model.env.close()


@pytest.mark.parametrize("name", [name for name in ALGORITHMS if name not in HER_SETTINGS])
def test_the_zoo_entries_of_the_package_algorithms_are_their_constructors_defaults(name):
    """Nothing restated by hand: every listed argument the constructor has, at its default unless the env's first
    table row changes it."""
    parameters = inspect.signature(ALGORITHMS[name].model_class.__init__).parameters
    for env_id, entry in yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text()).items():
        exceptions = first_row(env_id).algorithm_kwargs.get(name, {})
        listed = {key: entry[key] for key in LISTED if key in entry and key not in ("distance_class", "distance_kwargs")}
        expected = {key: exceptions.get(key, parameters[key].default) for key in LISTED if key in parameters}
        assert listed == {key: value for key, value in expected.items() if key in listed}, env_id
        assert set(LISTED) & set(parameters) <= set(entry), env_id
        assert entry["policy_kwargs"].startswith(f"dict(net_arch={list(DEFAULT_NET_ARCH)}, activation_fn=nn.SiLU")


def test_a_rows_exception_reaches_the_zoo_entry_of_its_env():
    """The car four-room's GCSL-NF draws geometric offsets (the row's measured choice), the car point mass's the
    constructor's default."""
    entries = yaml.safe_load((HYPERPARAMS / "gcslnf.yml").read_text())
    assert entries["sb3_gcslnf/CarFourRoom-v0"]["future_discount"] == 0.9
    assert entries["sb3_gcslnf/CarPointMass-v0"]["future_discount"] == "auto"


def test_a_rows_exception_the_entry_cannot_hold_is_refused(monkeypatch):
    row = ROWS["car_four_room"]
    monkeypatch.setitem(ROWS, "car_four_room", dataclasses.replace(row, algorithm_kwargs={"gcslnf": {"device": "cpu"}}))
    with pytest.raises(ValueError, match=r"exceptions \['device'\] of gcslnf have no place in its zoo entry"):
        package_settings("gcslnf", "sb3_gcslnf/CarFourRoom-v0")


def test_every_her_baseline_has_its_helpers_settings_and_the_papers_reward():
    assert set(HER_SETTINGS) == set(HELPERS)
    env_rewarded = {name for name in HELPERS if HELPERS[name](50)["replay_buffer_class"] is HerReplayBuffer}
    assert env_rewarded == {name for name, entry in ALGORITHMS.items() if entry.env_kwargs}  # p_phi's never read it
    assert all(ALGORITHMS[name].env_kwargs == {"reward_type": "l2"} for name in env_rewarded)


@pytest.mark.parametrize("name", HELPERS)
def test_the_her_entries_hold_the_helpers_settings(name):
    for env_id, entry in yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text()).items():
        helper, normalize = her_helper(name, env_id)
        assert entry.get("normalize", False) == normalize, env_id
        expected = helper(ENVIRONMENTS[env_id].max_episode_steps)
        plain = {key: value for key, value in expected.items() if isinstance(value, (int, float, str))}
        assert {key: entry[key] for key in plain} == plain, env_id
        written = eval(entry["replay_buffer_kwargs"], {"__builtins__": {}, "dict": dict})
        form = {"reward_form": "log_proximity"} if name.endswith("_learned") else {}  # the learned reward's form
        sb3_her = {"n_sampled_goal": 4, "goal_selection_strategy": "future"}
        assert written == expected["replay_buffer_kwargs"] == {**sb3_her, **form}, env_id
        assert entry.get("env_kwargs") == (ALGORITHMS[name].env_kwargs or None)


@pytest.mark.parametrize("helper", RL_ZOO3_SOURCES, ids=lambda helper: helper.__name__)
def test_the_extra_columns_take_every_setting_of_their_rl_zoo3_entry(helper):
    file, zoo_env = RL_ZOO3_SOURCES[helper]
    zoo = yaml.safe_load((Path(rl_zoo3.__file__).parent / "hyperparams" / file).read_text())[zoo_env]
    ours = helper(50)
    strings = {"policy_kwargs", "replay_buffer_kwargs"}  # rl-zoo3 writes them as Python text
    normalizes = {entry.settings: entry.normalize for entry in TQC_ENTRIES.values()}
    assert zoo.get("normalize", False) == normalizes.get(helper, False)  # make_her_tqc applies it
    for key in zoo.keys() - {"n_timesteps", "policy", "learning_starts", "replay_buffer_class", "normalize", *strings}:
        assert ours[key] == zoo[key], key
    for key in strings & zoo.keys():
        assert ours[key] == eval(zoo[key], {"__builtins__": {}, "dict": dict}), key
    assert ours["replay_buffer_class"] is HerReplayBuffer and ours["replay_buffer_kwargs"] == {
        "n_sampled_goal": 4, "goal_selection_strategy": "future"}  # fmt: skip
    assert set(ours) - set(zoo) <= {"learning_starts", "replay_buffer_class", "replay_buffer_kwargs"}
    assert ours["learning_starts"] >= max(zoo.get("learning_starts", 0), 2 * 50)  # HER samples finished episodes only


@pytest.mark.parametrize("name", ALGORITHMS)
def test_the_converter_rebuilds_what_the_sampler_gave_a_trial(name):
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    trial = study.ask()
    sampled = SAMPLERS[name](trial, 4, 1, {"using_her_replay_buffer": True, "her_kwargs": {}})
    if "action_noise" in sampled:  # rl-zoo3 rebuilds the noise object from these two when it loads a trial
        del sampled["action_noise"]
        sampled.update(noise_type=trial.params["noise_type"], noise_std=trial.params["noise_std"])
    assert CONVERTERS[name](trial.params) == sampled
    assert sampled  # a search space, not an empty one


def test_the_objective_is_minus_the_greedy_final_distance():
    model = small_model("gcslnf").learn(150)
    eval_env = make_vec_env(POINT_MASS, n_envs=1, seed=5)
    study = optuna.create_study(direction="maximize")
    callback = FinalDistanceTrialEvalCallback(eval_env, study.ask(), n_eval_episodes=4, eval_freq=1)
    callback.init_callback(model)
    assert callback.on_step()
    from sb3_gcslnf import evaluate_final_distance

    expected = evaluate_final_distance(model, make_vec_env(POINT_MASS, n_envs=1, seed=5), n_episodes=4)["distance"]
    assert callback.last_mean_reward == pytest.approx(-float(np.mean(expected)))
    assert callback.eval_idx == 1 and not callback.is_pruned
