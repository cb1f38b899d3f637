"""The env registry: registration, the paper's table metrics, scripted policies, the initial-bias action."""

import dataclasses
import importlib
import itertools

import gymnasium as gym
import pytest

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import CORE_ENVIRONMENTS, ENVIRONMENTS, EnvEntry
from sb3_gcslnf.envs.point_mass import RIGHT
from sb3_gcslnf.envs.rollout import play_episodes, run_episodes
from tests.benchmark_scripts import load_benchmark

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


@pytest.fixture(scope="module")
def envs_bounds():
    return load_benchmark("envs_bounds")


@pytest.fixture
def unscripted_entry():
    """A new entry without a scripted policy, registered for the test only."""
    entry = EnvEntry(
        id="sb3_gcslnf/UnscriptedPointMass-v0",
        entry_point="sb3_gcslnf.envs.point_mass:PointMassEnv",
        max_episode_steps=5,
        table_metrics=("distance",),
    )
    entry.register()
    yield entry
    del gym.registry[entry.id]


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


@pytest.mark.parametrize("entry", SCRIPTED, ids=entry_name)
def test_scripted_policy_acts_in_the_action_space_and_beats_random(entry, envs_bounds):
    action_space = make_or_skip(entry).action_space

    def checked_policy(env, obs):
        action = entry.scripted_policy(env, obs)
        assert action_space.contains(action), action
        return action

    scripted = run_episodes(entry.id, checked_policy, episodes=10, seed=0)
    random = run_episodes(entry.id, None, episodes=10, seed=0)
    # the goal distance by a clear margin (the seeds are fixed, so no flakiness); on LiDAR the goal's position, as
    # goal headings of any angle keep the scan distance high there, and no table metric worse than random's
    ratios = {metric: scripted[metric].mean() / random[metric].mean() for metric in ("distance", *entry.table_metrics)}
    assert ratios["position_distance" if entry.id == "sb3_gcslnf/LidarNav-v0" else "distance"] < 0.75, ratios
    assert max(ratios.values()) < 1.1, ratios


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


def test_envs_bounds_gives_an_env_without_scripted_policy_the_random_row_only(envs_bounds, unscripted_entry):
    environments = {**ENVIRONMENTS, unscripted_entry.id: unscripted_entry}
    entries = [environments["sb3_gcslnf/PointMass-v0"], environments[unscripted_entry.id]]
    rows = envs_bounds.table(entries, episodes=2, seed=0).splitlines()[2:]
    assert [row.split(" | ")[:3] for row in rows] == [
        ["| PointMass", "50", "random"],
        ["| PointMass", "50", "straight line"],
        ["| UnscriptedPointMass", "5", "random"],
    ]


def test_play_episodes_gives_each_step_in_order_from_seeded_resets():
    first = list(play_episodes("sb3_gcslnf/PointMass-v0", None, 2, seed=5))
    again = list(play_episodes("sb3_gcslnf/PointMass-v0", None, 2, seed=5))
    assert [len(steps) for steps in first] == [50, 50]  # the TimeLimit's T
    for steps in first:
        assert steps[-1].truncated and not any(step.truncated for step in steps[:-1])
        for step, following in itertools.pairwise(steps):
            assert (step.next_observation["achieved_goal"] == following.observation["achieved_goal"]).all()
    assert (
        first[0][0].observation["desired_goal"] == gym.make("sb3_gcslnf/PointMass-v0").reset(seed=5)[0]["desired_goal"]
    ).all()
    assert [step.action for step in first[1]] == [step.action for step in again[1]]  # random actions seeded too
    finals = run_episodes("sb3_gcslnf/PointMass-v0", None, 2, seed=5)["distance"]
    assert list(finals) == [steps[-1].info["distance"] for steps in first]


def test_play_episodes_without_an_end_plays_on():
    episodes = play_episodes("sb3_gcslnf/PointMass-v0", ENVIRONMENTS["sb3_gcslnf/PointMass-v0"].scripted_policy, None, 0)
    assert len([next(episodes) for _ in range(3)]) == 3
