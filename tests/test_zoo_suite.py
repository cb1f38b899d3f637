"""gymnasium-robotics' goal tasks in the zoo (``sb3_gcslnf.zoo.suite``): the entries of the suite's columns carry
rl-zoo3's own where it has one and the constructors' defaults where it has none, give each task one budget, and
each builds its model through rl-zoo3's ExperimentManager and trains a few steps with the final-distance evaluation;
the launcher registers the tasks' ids, and names the extra to install where gymnasium-robotics is missing.

The static checks need no gymnasium-robotics; those that build a task are skipped without it.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest
import rl_zoo3
import yaml
from rl_zoo3.exp_manager import ExperimentManager
from sb3_contrib import TQC
from stable_baselines3 import SAC, HerReplayBuffer

from sb3_gcslnf import GCSL
from sb3_gcslnf.zoo import register_with_zoo
from sb3_gcslnf.zoo import suite as suite_module
from sb3_gcslnf.zoo.launcher import HYPERPARAMS, zoo_arguments
from sb3_gcslnf.zoo.suite import ROBOTICS_SUITE, SUITE_ALGORITHMS, ZOO_ALGORITHMS, register_env, use_headless_opengl
from tests.test_zoo_hyperparams import FILES, assert_model_follows_entry, defaults, python_value, success_key

# gymnasium-robotics' tasks report no distance of their own: GoalMetrics says once per env that it reads the goals'
pytestmark = pytest.mark.filterwarnings(r"ignore:.* reports no \*distance in info:UserWarning")
needs_robotics = pytest.mark.skipif(
    importlib.util.find_spec("gymnasium_robotics") is None,
    reason="gymnasium-robotics is not installed: pip install 'sb3-gcslnf[robotics]'",
)
FETCH = [env_id for env_id in ROBOTICS_SUITE if env_id.startswith("Fetch")]
MAZES = [env_id for env_id in ROBOTICS_SUITE if "Maze" in env_id]
SUITE_ENTRIES = [(name, env_id) for name in SUITE_ALGORITHMS for env_id in ROBOTICS_SUITE]
ZOO_KEYS = {"n_timesteps", "policy", "monitor_kwargs"}  # what every entry writes (no constructor setting)
HER_COLUMNS = {"her_tqc": TQC, "her_sac": SAC}  # the env-rewarded HER columns, by the class of their defaults
# rl-zoo3's sources of each Fetch entry: (its file, its -v1 entry); SAC has an entry for Fetch Reach only, and its
# Push, Slide and Pick and Place entries take TQC's (tqc.yml shares that one between the Fetch and Panda tasks)
RL_ZOO3_FILES = {"her_tqc": {env_id: "tqc.yml" for env_id in FETCH}, "her_sac": {env_id: "tqc.yml" for env_id in FETCH}}
RL_ZOO3_FILES["her_sac"]["FetchReach-v4"] = "sac.yml"
EPISODE_LENGTHS = {"Fetch": 50, "PointMaze_UMaze": 300, "PointMaze_Medium": 600, "AntMaze_UMaze": 700}


def episode_length(env_id: str) -> int:
    """T of a task of the suite (gymnasium-robotics' registration; checked by ``test_the_suite_is_...``)."""
    return next(length for prefix, length in EPISODE_LENGTHS.items() if env_id.startswith(prefix))


def rl_zoo3_entry(name: str, env_id: str) -> dict[str, Any]:
    """rl-zoo3's entry that ``name``'s ``env_id`` carries (its -v1 task), its YAML merges resolved."""
    file = Path(rl_zoo3.__file__).parent / "hyperparams" / RL_ZOO3_FILES[name][env_id]
    return yaml.safe_load(file.read_text())[env_id.replace("-v4", "-v1")]


@pytest.fixture(scope="module", autouse=True)
def zoo():
    register_with_zoo()


# ---------------------------------------------------------------------------------------------- the files


@pytest.mark.parametrize("env_id", ROBOTICS_SUITE)
def test_every_column_of_a_task_trains_for_one_budget_rl_zoo3s_on_fetch(env_id):
    budgets = {name: FILES[name][env_id]["n_timesteps"] for name in SUITE_ALGORITHMS}
    assert len(set(budgets.values())) == 1, budgets
    if env_id in FETCH:
        assert budgets["her_tqc"] == rl_zoo3_entry("her_tqc", env_id)["n_timesteps"]
    else:  # a whole number of episodes
        assert budgets["gcslnf"] % episode_length(env_id) == 0


@pytest.mark.parametrize("name", ["gcslnf", "gcsl"])
def test_the_package_columns_take_their_constructors_defaults_on_the_suite(name):
    """But GCSL's random warm-up on the mazes: the steps of its 200 random episodes at T = 50, 10000, not 200 episodes."""
    warm_up = defaults(GCSL.__init__)["random_episodes"] * 50
    for env_id in ROBOTICS_SUITE:
        entry = FILES[name][env_id]
        if name == "gcsl" and env_id in MAZES:
            assert set(entry) == {*ZOO_KEYS, "random_episodes"}, env_id
            assert entry["random_episodes"] == round(warm_up / episode_length(env_id)), env_id
        else:
            assert set(entry) == ZOO_KEYS, env_id


@pytest.mark.parametrize("name, env_id", [(name, env_id) for name in HER_COLUMNS for env_id in FETCH])
def test_the_fetch_entries_carry_rl_zoo3s_v1_entry_to_v4(name, env_id):
    """Each of rl-zoo3's settings is written, or is the default it restates (SAC's and TQC's: 1e6 buffer, 256 batch,
    ent_coef "auto", 2 critics; HER's: 4 goals, "future"); learning_starts holds two episodes at least."""
    zoo, ours, model_class = rl_zoo3_entry(name, env_id), FILES[name][env_id], HER_COLUMNS[name]
    taken = {**defaults(model_class.__init__), "normalize": False, **ours}
    text = {"policy_kwargs", "replay_buffer_kwargs"}  # Python text rl-zoo3 evaluates
    for key in zoo.keys() - {"policy", "learning_starts"} - text:
        assert taken[key] == zoo[key], key
    policy = {**defaults(model_class.policy_aliases["MultiInputPolicy"].__init__), **python_value(ours["policy_kwargs"])}
    assert {key: policy[key] for key in python_value(zoo["policy_kwargs"])} == python_value(zoo["policy_kwargs"])
    her = {**defaults(HerReplayBuffer.__init__), **python_value(ours.get("replay_buffer_kwargs", "dict()"))}
    zoo_her = python_value(zoo["replay_buffer_kwargs"])
    assert {key: her[key] for key in zoo_her} == zoo_her
    assert taken["learning_starts"] >= max(zoo.get("learning_starts", 0), 2 * episode_length(env_id))
    assert set(ours) <= {*zoo, "monitor_kwargs"}  # nothing of ours beside rl-zoo3's


@pytest.mark.parametrize("name", HER_COLUMNS)
def test_the_maze_entries_are_the_defaults_with_her_and_two_episodes_before_learning(name):
    for env_id in MAZES:
        entry = FILES[name][env_id]
        assert set(entry) == {*ZOO_KEYS, "replay_buffer_class", "learning_starts"}, env_id
        assert entry["replay_buffer_class"] == "HerReplayBuffer"
        assert entry["learning_starts"] == 2 * episode_length(env_id)


def test_sac_rewarded_by_p_phi_differs_from_sac_with_her_by_the_buffer_alone():
    for env_id in ROBOTICS_SUITE:
        learned, rewarded = FILES["her_sac_learned"][env_id], FILES["her_sac"][env_id]
        assert learned["replay_buffer_class"] == "LearnedRewardHerReplayBuffer", env_id
        assert {**learned, "replay_buffer_class": "HerReplayBuffer"} == rewarded, env_id


def test_the_zoo_finds_the_suite_files_of_its_own_algorithms():
    for name in ZOO_ALGORITHMS:
        arguments = zoo_arguments("train", ["--algo", name, "--env", "FetchReach-v4"])
        assert arguments[-2:] == ["-conf", str(HYPERPARAMS / f"{name}.yml")]
    with pytest.raises(SystemExit, match=r"her_sac\.yml has no entry for --env sb3_gcslnf/PointMass-v0"):
        zoo_arguments("train", ["--algo", "her_sac", "--env", "sb3_gcslnf/PointMass-v0"])


# ---------------------------------------------------------------------------------------------- the tasks


@needs_robotics
@pytest.mark.parametrize("env_id", ROBOTICS_SUITE)
def test_the_suite_is_gymnasium_robotics_goal_tasks_with_box_actions(env_id):
    register_env(env_id)
    spec = gym.spec(env_id)
    assert spec.entry_point.startswith("gymnasium_robotics.") and spec.max_episode_steps == episode_length(env_id)
    env = gym.make(env_id)
    observation, _ = env.reset(seed=0)
    assert {"observation", "achieved_goal", "desired_goal"} <= set(observation)
    assert isinstance(env.action_space, gym.spaces.Box)
    *_, info = env.step(env.action_space.sample())
    assert success_key(env_id) in info  # what the entries' Monitor records
    env.close()


@needs_robotics
@pytest.mark.parametrize("name, env_id", SUITE_ENTRIES, ids=[f"{name}-{env_id}" for name, env_id in SUITE_ENTRIES])
def test_every_suite_entry_trains_a_few_steps_and_is_evaluated_by_the_final_distance(name, env_id, tmp_path):
    """Episodes of 10 steps, 4 of them, training after 2 with batches of 8; one greedy evaluation episode at the end."""
    register_env(env_id)
    small = {"learning_starts": 20, "batch_size": 8, "buffer_size": 1000}
    if name == "gcsl":  # GCSL's warm-up is counted in random episodes, which set its learning_starts
        small = {"random_episodes": 2, "batch_size": 8, "buffer_size": 1000}
    manager = ExperimentManager(argparse.Namespace(), name, env_id, str(tmp_path), n_timesteps=40, eval_freq=40,
                                n_eval_episodes=1, hyperparams=small, env_kwargs={"max_episode_steps": 10},
                                log_interval=-1, verbose=0, config=str(HYPERPARAMS / f"{name}.yml"))  # fmt: skip
    model, _ = manager.setup_experiment()
    assert_model_follows_entry(name, model, FILES[name][env_id], overridden=set(small))
    manager.learn(model)
    assert model.num_timesteps == 40 and model._n_updates > 0
    if name == "her_sac_learned":
        assert np.isfinite(model.replay_buffer.distance_loss)  # p_phi trained on the finished episodes
    evaluations = np.load(Path(manager.save_path) / "evaluations.npz")
    assert evaluations["final_distance"].shape == (1, 1) and np.all(np.isfinite(evaluations["final_distance"]))
    monitor = pd.read_csv(Path(manager.save_path) / "0.monitor.csv", skiprows=1)
    assert len(monitor) == 4 and success_key(env_id) in monitor.columns
    model.env.close()


@needs_robotics
def test_the_launcher_registers_a_suite_id_in_a_fresh_process():
    code = (
        "import gymnasium as gym; from sb3_gcslnf.zoo.suite import register_env; "
        "before = 'PointMaze_UMaze-v3' in gym.registry; register_env('PointMaze_UMaze-v3'); "
        "print(before, 'PointMaze_UMaze-v3' in gym.registry)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["False", "True"]


def test_a_suite_id_without_gymnasium_robotics_names_the_extra(monkeypatch):
    monkeypatch.setattr(suite_module.importlib.util, "find_spec", lambda name: None)
    monkeypatch.setattr(suite_module.gym, "registry", {})  # as in a process that has not imported gymnasium-robotics
    with pytest.raises(SystemExit, match=r"PointMaze_UMaze-v3 is a gymnasium-robotics env.*sb3-gcslnf\[robotics\]"):
        register_env("PointMaze_UMaze-v3")
    # an id nobody registers is left to rl-zoo3, which suggests the closest one; no --env, nothing to register
    assert register_env("NoSuchEnv-v0") is None and register_env(None) is None


def test_record_video_draws_mujocos_frames_through_egl_without_a_display_and_keeps_a_set_mujoco_gl(monkeypatch):
    monkeypatch.setattr(suite_module.sys, "platform", "linux")
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL"):
        monkeypatch.delenv(name, raising=False)
    use_headless_opengl()
    assert suite_module.os.environ["MUJOCO_GL"] == "egl"
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    use_headless_opengl()
    assert suite_module.os.environ["MUJOCO_GL"] == "osmesa"
    monkeypatch.delenv("MUJOCO_GL")
    monkeypatch.setenv("DISPLAY", ":0")  # a window can open: MuJoCo's default stays
    use_headless_opengl()
    assert "MUJOCO_GL" not in suite_module.os.environ


@pytest.mark.slow
@needs_robotics
def test_the_zoo_trains_plays_and_films_fetch_reach_under_its_own_id_without_a_display(tmp_path):
    """As a user runs it, without --gym-packages, DISPLAY or MUJOCO_GL (MuJoCo's frames through EGL)."""
    environment = {key: value for key, value in os.environ.items() if key not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}

    def zoo(*arguments: str) -> str:
        done = subprocess.run([sys.executable, "-m", "sb3_gcslnf.zoo", *arguments], cwd=tmp_path, capture_output=True,
                              text=True, timeout=300, env=environment)  # fmt: skip
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        return done.stdout

    zoo("train", "--algo", "gcslnf", "--env", "FetchReach-v4", "-n", "100", "--eval-freq", "100", "--eval-episodes", "1",
        "-f", "logs", "--seed", "0")  # fmt: skip
    assert "2 episodes, mean final distance" in zoo("enjoy", "--algo", "gcslnf", "--env", "FetchReach-v4", "-f", "logs",
                                                    "--no-render", "-n", "100")  # fmt: skip
    zoo("record_video", "--algo", "gcslnf", "--env", "FetchReach-v4", "-f", "logs", "-n", "50")
    (video,) = (tmp_path / "logs" / "gcslnf" / "FetchReach-v4_1" / "videos").glob("*.mp4")
    assert video.stat().st_size > 0
