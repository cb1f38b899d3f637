"""Episodes played from seeded resets (``instruments.rollout``): the scripted policies against random ones, and the
bounds table built on them (``reproduction/benchmarks/envs_bounds.py``)."""

import itertools

import gymnasium as gym
import pytest

import sb3_gcslnf  # noqa: F401  (registers the envs)
from gcslnf_reproduction.instruments.rollout import play_episodes, run_episodes
from reproduction.tests.benchmark_scripts import load_benchmark
from sb3_gcslnf.envs import ENVIRONMENTS, EnvEntry

SCRIPTED = [entry for entry in ENVIRONMENTS.values() if entry.scripted_policy is not None]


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


@pytest.mark.parametrize("entry", SCRIPTED, ids=lambda entry: entry.name)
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
