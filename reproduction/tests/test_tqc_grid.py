"""The grid's TQC + HER runs: rl-zoo3's FetchReach-v1 entry normalises through VecNormalize, and the grid keeps those
statistics in its checkpoints, its kept models and every evaluation."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from sb3_contrib import TQC
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from gcslnf_reproduction.identity import configuration
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec
from reproduction.tests.grid_runs import killed_after_the_first_checkpoint
from sb3_gcslnf.common.checkpoints import latest_checkpoint
from sb3_gcslnf.common.evaluation import as_trained

CAR = "sb3_gcslnf/CarPointMass-v0"


def test_the_grids_tqc_runs_take_the_fetch_reach_entry_on_the_reaching_rows():
    car, push = (configuration(RunSpec("her_tqc", row, 0, 100)) for row in ("car_point_mass", "fetch_push"))
    assert car["normalization"]["norm_obs"] and car["hyperparameters"]["batch_size"] == 256
    assert "normalization" not in push and push["hyperparameters"]["batch_size"] == 2048


def test_a_normalised_run_resumes_with_its_statistics_and_keeps_them_with_its_model(tmp_path, monkeypatch):
    spec = RunSpec("her_tqc", "car_point_mass", 0, steps=400, eval_freq=200, eval_episodes=2, final_episodes=2,
                   overrides=(("learning_starts", 100), ("buffer_size", 10_000)), keep_model=True)  # fmt: skip
    killed_after_the_first_checkpoint(spec, tmp_path, monkeypatch)
    found = latest_checkpoint(TQC, spec.checkpoint_folder(tmp_path), gym.make(CAR, reward_type="l2"), with_progress=True)
    assert found is not None and found.steps == 200
    statistics = found.model.get_vec_normalize_env()
    assert statistics is not None and statistics.obs_rms["observation"].count > 200  # the steps and resets seen
    with pytest.warns(UserWarning, match="truncated"):  # HER's buffer drops the checkpoint's running episode
        result = run(spec, tmp_path)
    assert result["resumed_at_steps"] == [200] and result["updates"] > 0

    kept = spec.result_file(tmp_path)
    raw = make_vec_env(CAR, n_envs=1, seed=5)
    trained = VecNormalize.load(str(kept.with_suffix(".vecnormalize.pkl")), make_vec_env(CAR, n_envs=1, seed=5))
    model = TQC.load(kept.with_suffix(".zip"), env=trained)  # HER needs its env
    seen = as_trained(model, make_vec_env(CAR, n_envs=1, seed=5)).reset()
    expected = trained.normalize_obs(raw.reset())
    assert all(np.allclose(seen[key], expected[key]) for key in expected)
    assert not np.allclose(seen["observation"], raw.reset()["observation"])
