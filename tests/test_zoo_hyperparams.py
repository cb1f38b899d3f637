"""The rl-zoo3 files of ``hyperparams/``: one entry per env an algorithm supports (the package's, and
gymnasium-robotics' suite for the suite's columns), each building its model through rl-zoo3's own ExperimentManager,
none restating a default, the HER entries holding their helpers' settings; the Optuna samplers, converters and
objective. ``test_zoo_suite.py`` checks the suite's entries against rl-zoo3's and trains each."""

from __future__ import annotations

import argparse
import functools
import inspect
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import optuna
import pytest
import rl_zoo3
import yaml
from gymnasium.envs.registration import load_env_creator
from rl_zoo3.exp_manager import ExperimentManager
from stable_baselines3 import HerReplayBuffer
from stable_baselines3.common.env_util import make_vec_env
from torch import nn

from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS, EpisodeReplayBuffer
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
from sb3_gcslnf.zoo.launcher import HYPERPARAMS, zoo_algorithms
from sb3_gcslnf.zoo.objective import FinalDistanceTrialEvalCallback
from sb3_gcslnf.zoo.samplers import CONVERTERS, SAMPLERS
from sb3_gcslnf.zoo.suite import ROBOTICS_SUITE, SUITE_ALGORITHMS, ZOO_ALGORITHMS
from tests.algorithm_checks import POINT_MASS, small_model

NAMES = [*ALGORITHMS, *ZOO_ALGORITHMS]  # every --algo of the package's zoo
FILES = {name: yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text()) for name in NAMES}
ENTRIES = [(name, env_id) for name, entries in FILES.items() for env_id in entries]
ENTRY_IDS = [f"{name}-{env_id.split('/')[-1]}" for name, env_id in ENTRIES]
# the entries of the package's envs; gymnasium-robotics' (``ROBOTICS_SUITE``) are built and trained by test_zoo_suite.py,
# with small buffers: SB3's HerReplayBuffer fills one dict per slot of its 1e6, seconds per model
PACKAGE_ENTRIES = [(name, env_id) for name, env_id in ENTRIES if env_id in ENVIRONMENTS]
PACKAGE_IDS = [f"{name}-{env_id.split('/')[-1]}" for name, env_id in PACKAGE_ENTRIES]
# rl-zoo3's own keys: what it reads besides the constructor's arguments (the budget, the noise it builds, VecNormalize)
ZOO_KEYS = {"n_timesteps", "policy", "monitor_kwargs", "normalize", "noise_type", "noise_std", "env_kwargs"}
TEXT_KEYS = {"policy_kwargs", "replay_buffer_kwargs"}  # Python text that rl-zoo3 evaluates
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


def python_value(text: str) -> Any:
    """A setting rl-zoo3 evaluates (``"dict(net_arch=[64, 64])"``), read here with only ``dict`` and ``nn`` in sight."""
    return eval(text, {"__builtins__": {}, "dict": dict, "nn": nn})


def defaults(function: Any) -> dict[str, Any]:
    """The keyword arguments of ``function`` that have defaults, with them."""
    return {p.name: p.default for p in inspect.signature(function).parameters.values() if p.default is not p.empty}


def registered_class(name: str) -> type:
    """The class an algorithm is registered with (SB3's own for the HER baselines), not the one the zoo trains."""
    return ALGORITHMS[name].model_class if name in ALGORITHMS else ZOO_ALGORITHMS[name]


def action_space(env_id: str) -> gym.spaces.Space:
    """The action space of a registered env, without building Fetch or a maze (whose gymnasium-robotics may be
    missing): every task of gymnasium-robotics' suite has Box actions (``test_zoo_suite.py`` builds them)."""
    if env_id not in ENVIRONMENTS or ENVIRONMENTS[env_id].extra == "robotics":
        return gym.spaces.Box(-1.0, 1.0, shape=(4,))
    return gym.make(env_id).action_space


def success_key(env_id: str) -> str:
    """The ``info`` key of an episode's success: the package's envs and Fetch report ``is_success``, the mazes
    ``success``."""
    return "success" if "Maze" in env_id else "is_success"


def buffer_class(name: str, entry: dict[str, Any]) -> type:
    """The entry's replay buffer class, else the algorithm's own (the package's algorithms' ``buffer_class``)."""
    classes = {"HerReplayBuffer": HerReplayBuffer, "LearnedRewardHerReplayBuffer": LearnedRewardHerReplayBuffer}
    if "replay_buffer_class" in entry:
        return classes[entry["replay_buffer_class"]]
    return getattr(registered_class(name), "buffer_class", EpisodeReplayBuffer)


@pytest.mark.parametrize("name", NAMES)
def test_each_file_covers_every_env_of_its_action_type(name):
    """The package's envs of the algorithm's action type, then gymnasium-robotics' suite for the suite's columns."""
    entry = ALGORITHMS.get(name)
    expected = [env_id for env_id in ENVIRONMENTS if entry is not None and entry.supports(action_space(env_id))]
    expected += list(ROBOTICS_SUITE) if name in SUITE_ALGORITHMS else []
    assert expected  # every algorithm has an env
    assert list(FILES[name]) == expected
    for env_id, entry in FILES[name].items():
        assert entry["policy"] == "MultiInputPolicy" and entry["n_timesteps"] > 0
        # the package's envs report the distance too; gymnasium-robotics' tasks their success only
        recorded = ("is_success", "distance") if env_id in ENVIRONMENTS else (success_key(env_id),)
        assert entry["monitor_kwargs"] == f"dict(info_keywords={recorded!r})", env_id


def assert_model_follows_entry(name: str, model: Any, entry: dict[str, Any], overridden: set[str] = frozenset()) -> None:
    """``model``, built by rl-zoo3 from ``entry`` of ``name``'s file (with the keys ``overridden`` replaced), is the
    class the zoo trains, with each of the entry's settings."""
    registered = registered_class(name)
    assert type(model) is SAVING_P_PHI.get(registered, registered) is zoo_algorithms()[name]  # those that save p_phi
    for key in entry.keys() - ZOO_KEYS - TEXT_KEYS - {"learning_rate", "train_freq", "replay_buffer_class"} - overridden:
        assert getattr(model, key) == entry[key], key
    assert model.lr_schedule(1.0) == entry.get("learning_rate", defaults(registered.__init__)["learning_rate"])
    assert type(model.replay_buffer) is buffer_class(name, entry)
    written = python_value(entry.get("policy_kwargs", "dict()"))
    assert {key: model.policy_kwargs[key] for key in written} == written
    assert (model.get_vec_normalize_env() is not None) == entry.get("normalize", False)  # rl-zoo3 wraps the env


@pytest.mark.parametrize("name, env_id", PACKAGE_ENTRIES, ids=PACKAGE_IDS)
def test_every_entry_builds_its_model_in_rl_zoo3(name, env_id, tmp_path):
    if ENVIRONMENTS[env_id].extra:
        pytest.importorskip("gymnasium_robotics")
    config = str(HYPERPARAMS / f"{name}.yml")
    manager = ExperimentManager(argparse.Namespace(), name, env_id, str(tmp_path), n_timesteps=1, verbose=0, config=config)
    model, _ = manager.setup_experiment()
    assert_model_follows_entry(name, model, FILES[name][env_id])
    model.env.close()


@pytest.mark.parametrize("name, env_id", ENTRIES, ids=ENTRY_IDS)
def test_no_entry_restates_a_default(name, env_id):
    """What an entry writes differs from what its class, policy, buffer and env would take anyway."""
    entry, model_class = FILES[name][env_id], registered_class(name)
    for key in entry.keys() - ZOO_KEYS - TEXT_KEYS:
        assert entry[key] != defaults(model_class.__init__).get(key, object()), key
    policy = model_class.policy_aliases["MultiInputPolicy"]
    policy = getattr(policy, "policy_class_for", lambda space: policy)(action_space(env_id))
    owners = {"policy_kwargs": policy.__init__, "replay_buffer_kwargs": buffer_class(name, entry).__init__}
    if "env_kwargs" in entry:
        owners["env_kwargs"] = load_env_creator(gym.spec(env_id).entry_point)
    for key, owner in owners.items():
        written = entry.get(key, {})
        written = python_value(written) if isinstance(written, str) else written
        assert not {k: v for k, v in written.items() if defaults(owner).get(k, object()) == v}, (key, written)


@pytest.mark.parametrize("name", HELPERS)
def test_the_her_entries_hold_their_helpers_settings(name):
    """The zoo trains what ``make_her_*`` builds: each of the helper's settings is written, or is the class's default."""
    model_defaults = defaults(ALGORITHMS[name].model_class.__init__)
    for env_id, entry in FILES[name].items():
        if env_id not in ENVIRONMENTS:
            continue  # gymnasium-robotics' tasks under their own reward: rl-zoo3's entries (test_zoo_suite.py)
        helper = HELPERS[name]
        if name == "her_tqc":  # rl-zoo3's FetchReach-v1 entry normalises, its FetchPush-v1 one does not
            normalizes = entry.get("normalize", False)
            helper = next(settings for settings, normalize in TQC_ENTRIES.values() if normalize == normalizes)
        expected = helper(ENVIRONMENTS[env_id].max_episode_steps)
        plain = {key: value for key, value in expected.items() if isinstance(value, (int, float, str))}
        assert {key: entry.get(key, model_defaults[key]) for key in plain} == plain, env_id
        assert buffer_class(name, entry) is expected["replay_buffer_class"], env_id
        buffer_defaults = defaults(expected["replay_buffer_class"].__init__)
        written = {**buffer_defaults, **python_value(entry.get("replay_buffer_kwargs", "dict()"))}
        assert {key: written[key] for key in expected["replay_buffer_kwargs"]} == expected["replay_buffer_kwargs"], env_id
        policy = ALGORITHMS[name].model_class.policy_aliases["MultiInputPolicy"]
        written = {**defaults(policy.__init__), **python_value(entry["policy_kwargs"])}
        assert {key: written[key] for key in expected["policy_kwargs"]} == expected["policy_kwargs"], env_id
        noise = expected.get("action_noise")
        assert entry.get("noise_std") == (None if noise is None else float(noise._sigma[0])), env_id
        assert entry.get("env_kwargs") == (ALGORITHMS[name].env_kwargs or None), env_id


def test_every_her_baseline_has_its_helpers_settings_and_the_papers_reward():
    assert {name for name, entry in ALGORITHMS.items() if not hasattr(entry.model_class, "supported_action_spaces")} == {
        *HELPERS}  # fmt: skip
    env_rewarded = {name for name in HELPERS if HELPERS[name](50)["replay_buffer_class"] is HerReplayBuffer}
    assert env_rewarded == {name for name, entry in ALGORITHMS.items() if entry.env_kwargs}  # p_phi's never read it
    assert all(ALGORITHMS[name].env_kwargs == {"reward_type": "l2"} for name in env_rewarded)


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


@pytest.mark.parametrize("name", NAMES)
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
