"""The env registry: registration, the paper's table metrics, scripted policies, the initial-bias action."""

import dataclasses
import importlib

import gymnasium as gym
import pytest

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import CORE_ENVIRONMENTS, ENVIRONMENTS, EnvEntry
from sb3_gcslnf.envs.point_mass import RIGHT

ENTRIES = list(ENVIRONMENTS.values())
SCRIPTED = [entry for entry in ENTRIES if entry.scripted_policy is not None]
PAPER_TABLE_METRICS = {  # the final-step info keys of the paper's table 3 / 4 rows, in its order
    "PointMass": ("distance",),
    "PointMassObstacle": ("distance",),
    "FourRoom": ("distance",),
    "LidarNav": ("orientation_distance", "position_distance"),
    "Pusher": ("puck_distance", "ee_distance"),
    "CarPointMass": ("position_distance", "velocity_distance"),
    "CarFourRoom": ("position_distance", "velocity_distance"),
    "FetchReach": ("distance",),
    "FetchPush": ("distance",),
}


def entry_name(entry: EnvEntry) -> str:
    return entry.name


def make_or_skip(entry: EnvEntry) -> gym.Env:
    try:
        return gym.make(entry.id)
    except ImportError as error:
        pytest.skip(f"{entry.id} needs the `{entry.extra}` extra: {error}")


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_name)
def test_each_entry_is_registered_with_its_entry_point_and_horizon(entry):
    assert ENVIRONMENTS[entry.id] is entry
    spec = gym.spec(entry.id)
    assert spec.entry_point == entry.entry_point
    assert spec.max_episode_steps == entry.max_episode_steps


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_name)
def test_each_entry_is_declared_in_its_env_module(entry):
    module_name, builder = entry.entry_point.split(":")
    module = importlib.import_module(module_name)
    assert callable(getattr(module, builder))
    assert any(value is entry for value in vars(module).values())


def test_core_environments_are_the_entries_without_an_extra():
    assert tuple(entry.id for entry in ENTRIES if entry.extra is None) == CORE_ENVIRONMENTS
    assert {entry.name: entry.extra for entry in ENTRIES if entry.extra} == {"FetchReach": "robotics", "FetchPush": "robotics"}


def test_table_metrics_follow_the_papers_tables():
    assert {entry.name: entry.table_metrics for entry in ENTRIES} == PAPER_TABLE_METRICS


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_name)
def test_table_metrics_are_in_info_after_reset_and_step(entry):
    env = make_or_skip(entry)
    _, info = env.reset(seed=0)
    assert set(entry.table_metrics) <= set(info)
    *_, info = env.step(env.action_space.sample())
    assert set(entry.table_metrics) <= set(info)


def test_every_core_env_has_a_scripted_policy():
    assert all(ENVIRONMENTS[env_id].scripted_policy is not None for env_id in CORE_ENVIRONMENTS)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_name)
def test_initial_bias_action_is_none_or_a_valid_discrete_action(entry):
    if entry.initial_bias_action is None:
        return
    action_space = make_or_skip(entry).action_space
    assert isinstance(action_space, gym.spaces.Discrete)
    assert action_space.contains(entry.initial_bias_action)


def test_only_the_point_mass_pushes_up_right():
    assert {entry.name: entry.initial_bias_action for entry in ENTRIES if entry.initial_bias_action is not None} == {
        "PointMass": RIGHT
    }


def test_entries_are_frozen_and_a_scripted_policy_needs_a_name():
    entry = ENVIRONMENTS["sb3_gcslnf/PointMass-v0"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        entry.max_episode_steps = 10
    with pytest.raises(ValueError, match="scripted_policy_name"):
        dataclasses.replace(entry, scripted_policy_name="")
    with pytest.raises(ValueError, match="table_metrics"):
        dataclasses.replace(entry, table_metrics=())
