"""Nothing lost, nothing joined: loading a buffer into a running model, resuming from checkpoints, a killed run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.callbacks import CheckpointCallback

from sb3_gcslnf import GCSLNF, EpisodeReplayBuffer
from tests.algorithm_checks import POINT_MASS, small_model


def finished_episodes(buffer: EpisodeReplayBuffer) -> list[tuple[int, int, int]]:
    """(env column, start position, length) of every finished episode in the buffer."""
    position, env = np.divmod(buffer._finished()[1], buffer.n_envs)
    return [(int(e), int(p), int(buffer.episode_length[p, e])) for p, e in zip(position, env, strict=True)]


def assert_episodes_are_seamless(buffer: EpisodeReplayBuffer) -> None:
    """Inside every finished episode, each observation is the previous step's next observation."""
    for env, start, length in finished_episodes(buffer):
        positions = (start + np.arange(length)) % buffer.buffer_size
        for key in ("observation", "achieved_goal"):
            following = buffer.observations[key][positions[1:], env]
            np.testing.assert_array_equal(following, buffer.next_observations[key][positions[:-1], env], err_msg=key)


def test_loading_a_buffer_into_a_running_model_never_joins_two_trajectories(tmp_path):
    model = small_model("gcslnf").learn(125)  # two finished episodes, 25 steps of a third
    model.save_replay_buffer(tmp_path / "buffer")
    model.learn(10, reset_num_timesteps=False)  # the env is now 35 steps into its episode
    with pytest.warns(UserWarning, match=r"dropped 1 unfinished episode\(s\), 25 transition\(s\)"):
        model.load_replay_buffer(tmp_path / "buffer")
    model.learn(50, reset_num_timesteps=False)
    assert sorted(length for *_, length in finished_episodes(model.replay_buffer)) == [15, 50, 50]
    assert_episodes_are_seamless(model.replay_buffer)


def test_resuming_from_a_checkpoint_reports_the_unfinished_episode(tmp_path):
    checkpoints = CheckpointCallback(save_freq=130, save_path=str(tmp_path), save_replay_buffer=True)
    small_model("gcslnf").learn(150, callback=checkpoints)
    resumed = GCSLNF.load(tmp_path / "rl_model_130_steps", env=gym.make(POINT_MASS))
    # SB3 saves a checkpoint after step 130 and before storing it: the buffer holds 129 transitions
    with pytest.warns(UserWarning, match=r"dropped 1 unfinished episode\(s\), 29 transition\(s\)"):
        resumed.load_replay_buffer(tmp_path / "rl_model_replay_buffer_130_steps")
    assert resumed.replay_buffer.n_finished_episodes == 2
    resumed.learn(120, reset_num_timesteps=False)
    assert resumed.num_timesteps == 250 and resumed.replay_buffer.n_finished_episodes == 4
    assert_episodes_are_seamless(resumed.replay_buffer)


def test_learn_that_resets_the_env_says_what_it_drops():
    model = small_model("gcslnf").learn(120)
    with pytest.warns(UserWarning, match=r"learn\(\) resets the env: dropped 1 unfinished episode\(s\), 20 transition"):
        model.learn(10)


TRAINER = textwrap.dedent(
    """
    import sys
    from stable_baselines3.common.callbacks import CheckpointCallback
    from tests.algorithm_checks import small_model

    checkpoints = CheckpointCallback(save_freq=130, save_path=sys.argv[1], save_replay_buffer=True)
    small_model("gcslnf").learn(1_000_000, callback=checkpoints)
    """
)


def last_whole_checkpoint(folder: Path) -> tuple[int, GCSLNF, Path]:
    """The newest checkpoint whose model loads and whose buffer file exists (a kill may cut the newest short)."""
    for steps in sorted((int(path.stem.split("_")[2]) for path in folder.glob("rl_model_*_steps.zip")), reverse=True):
        buffer_file = folder / f"rl_model_replay_buffer_{steps}_steps.pkl"
        try:
            model = GCSLNF.load(folder / f"rl_model_{steps}_steps", env=gym.make(POINT_MASS))
        except Exception:
            continue
        if buffer_file.exists():
            return steps, model, buffer_file
    raise AssertionError(f"no whole checkpoint in {folder}")


def test_a_killed_run_resumes_from_its_last_checkpoint(tmp_path):
    root = Path(__file__).parents[1]
    environment = {**os.environ, "PYTHONPATH": str(root)}
    trainer = subprocess.Popen([sys.executable, "-c", TRAINER, str(tmp_path)], cwd=root, env=environment)
    try:
        deadline = time.monotonic() + 120
        while not (tmp_path / "rl_model_replay_buffer_390_steps.pkl").exists():
            assert trainer.poll() is None and time.monotonic() < deadline, "the trainer stopped or never checkpointed"
            time.sleep(0.1)
        time.sleep(0.3)  # mid-run: between checkpoints, or while writing the next one
    finally:
        trainer.send_signal(signal.SIGKILL)
        trainer.wait()
    assert trainer.returncode == -signal.SIGKILL
    steps, resumed, buffer_file = last_whole_checkpoint(tmp_path)
    assert steps >= 390
    stored = steps - 1  # SB3 saves a checkpoint after a step and before storing it
    report = rf"dropped 1 unfinished episode\(s\), {stored % 50} transition\(s\)"  # lost, and reported
    with pytest.warns(UserWarning, match=report):
        resumed.load_replay_buffer(buffer_file)
    assert resumed.num_timesteps == steps and resumed.replay_buffer.n_finished_episodes == stored // 50
    optimizer_steps = int(resumed.policy.q_optimizer.state_dict()["state"][0]["step"])
    assert optimizer_steps == resumed._n_updates > 0  # the optimizer state continues where it stopped
    resumed.learn(100, reset_num_timesteps=False)
    assert resumed.num_timesteps == steps + 100
    assert int(resumed.policy.q_optimizer.state_dict()["state"][0]["step"]) > optimizer_steps
    assert_episodes_are_seamless(resumed.replay_buffer)
