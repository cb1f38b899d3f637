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

from sb3_gcslnf import GCSL, GCSLNF, EpisodeReplayBuffer
from sb3_gcslnf.common.checkpoints import checkpoint_steps, load_latest_checkpoint
from tests.algorithm_checks import POINT_MASS, small_model


def finished_episodes(buffer: EpisodeReplayBuffer) -> list[tuple[int, int, int]]:
    """(env column, start position, length) of every finished episode in the buffer."""
    position, env = np.divmod(buffer.episode_firsts(), buffer.n_envs)
    return [(int(e), int(p), int(buffer.episode_length[p, e])) for p, e in zip(position, env, strict=True)]


def assert_episodes_are_seamless(buffer: EpisodeReplayBuffer) -> None:
    """Inside every finished episode, each observation is the previous step's next observation."""
    for env, start, length in finished_episodes(buffer):
        positions = (start + np.arange(length)) % buffer.buffer_size
        for key in ("observation", "achieved_goal"):
            following = buffer.observations[key][positions[1:], env]
            np.testing.assert_array_equal(following, buffer.next_observations[key][positions[:-1], env], err_msg=key)


def test_loading_a_buffer_into_a_running_model_never_joins_two_trajectories(tmp_path):
    model = small_model("gcslnf").learn(124)  # two finished episodes, 24 steps of a third (steps come in fours)
    model.save_replay_buffer(tmp_path / "buffer")
    model.learn(12, reset_num_timesteps=False)  # the env is now 36 steps into its episode
    with pytest.warns(UserWarning, match=r"dropped 1 unfinished episode\(s\), 24 transition\(s\)"):
        model.load_replay_buffer(tmp_path / "buffer")
    model.learn(48, reset_num_timesteps=False)
    assert sorted(length for *_, length in finished_episodes(model.replay_buffer)) == [14, 50, 50]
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


def test_a_killed_run_resumes_from_its_last_checkpoint(tmp_path):
    root = Path(__file__).parents[1]
    environment = {**os.environ, "PYTHONPATH": str(root)}
    trainer = subprocess.Popen([sys.executable, "-c", TRAINER, str(tmp_path)], cwd=root, env=environment)
    try:
        deadline = time.monotonic() + 120
        while not (tmp_path / "rl_model_520_steps.zip").exists():  # so the 390 checkpoint is whole
            assert trainer.poll() is None and time.monotonic() < deadline, "the trainer stopped or never checkpointed"
            time.sleep(0.1)
        time.sleep(0.3)  # mid-run: between checkpoints, or while writing the next one
    finally:
        trainer.send_signal(signal.SIGKILL)
        trainer.wait()
    assert trainer.returncode == -signal.SIGKILL
    with pytest.warns(UserWarning, match=r"dropped 1 unfinished episode\(s\)") as reports:
        steps, resumed = load_latest_checkpoint(GCSLNF, tmp_path, gym.make(POINT_MASS))  # skips files cut short
    assert steps >= 390
    stored = steps - 1  # SB3 saves a checkpoint after a step and before storing it
    assert f"{stored % 50} transition(s)" in str(reports[-1].message)  # the running episode: lost, and reported
    assert resumed.num_timesteps == steps and resumed.replay_buffer.n_finished_episodes == stored // 50
    optimizer_steps = int(resumed.policy.q_optimizer.state_dict()["state"][0]["step"])
    assert optimizer_steps == resumed._n_updates > 0  # the optimizer state continues where it stopped
    resumed.learn(100, reset_num_timesteps=False)
    assert resumed.num_timesteps == steps + 100
    assert int(resumed.policy.q_optimizer.state_dict()["state"][0]["step"]) > optimizer_steps
    assert_episodes_are_seamless(resumed.replay_buffer)


def test_the_newest_checkpoint_cut_short_by_a_kill_is_skipped(tmp_path):
    checkpoints = CheckpointCallback(save_freq=60, save_path=str(tmp_path), save_replay_buffer=True)
    small_model("gcslnf").learn(180, callback=checkpoints)
    assert checkpoint_steps(tmp_path) == [180, 120, 60]
    newest = tmp_path / "rl_model_replay_buffer_180_steps.pkl"
    newest.write_bytes(newest.read_bytes()[: newest.stat().st_size // 2])  # as a kill mid-write leaves it
    with pytest.warns(UserWarning, match="dropped 1 unfinished episode"):
        steps, model = load_latest_checkpoint(GCSLNF, tmp_path, gym.make(POINT_MASS))
    assert steps == model.num_timesteps == 120
    with pytest.raises(TypeError, match=r"rl_model_180_steps.zip does not load as a GCSL \(KeyError.*saved by another"):
        load_latest_checkpoint(GCSL, tmp_path, gym.make(POINT_MASS))  # GCSL-NF's checkpoints, read as GCSL's
    assert load_latest_checkpoint(GCSLNF, tmp_path / "empty", gym.make(POINT_MASS)) is None
