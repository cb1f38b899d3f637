"""The rl-zoo3 launcher end to end, each command in its own process as a user runs it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sb3_gcslnf import GCSLNF
from sb3_gcslnf.zoo import main
from sb3_gcslnf.zoo.launcher import zoo_arguments

ENV = "sb3_gcslnf/PointMass-v0"
SMALL = ["-params", "policy_kwargs:dict(net_arch=[32, 32])", "batch_size:32", "distance_kwargs:dict(net_arch=[32, 32])"]


def zoo(*arguments: str, cwd: Path) -> str:
    """Run ``python -m sb3_gcslnf.zoo ...`` and return its output; fail with it when the command fails."""
    done = subprocess.run([sys.executable, "-m", "sb3_gcslnf.zoo", *arguments], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    """500 steps of gcslnf on point mass through the zoo, with an eval and a checkpoint every 250 steps."""
    logs = tmp_path_factory.mktemp("zoo")
    zoo("train", "--algo", "gcslnf", "--env", ENV, "-n", "500", "--eval-freq", "250", "--eval-episodes", "2",
        "--save-freq", "250", "-f", str(logs), "--seed", "0", *SMALL, cwd=logs)  # fmt: skip
    return logs / "gcslnf" / "sb3_gcslnf-PointMass-v0_1"


def test_train_saves_the_model_checkpoints_evaluations_and_a_monitor_with_distances(trained):
    model = GCSLNF.load(trained / "sb3_gcslnf-PointMass-v0.zip")
    assert model.num_timesteps == 500 and model.policy.net_arch == [32, 32]
    assert {path.name for path in trained.glob("rl_model_*_steps.zip")} == {"rl_model_250_steps.zip", "rl_model_500_steps.zip"}
    evaluations = np.load(trained / "evaluations.npz")
    assert evaluations["timesteps"].tolist() == [250, 500] and evaluations["final_distance"].shape == (2, 2)
    np.testing.assert_array_equal(evaluations["results"], -evaluations["final_distance"])  # rl-zoo3 maximises
    assert (trained / "best_model.zip").exists()  # the closest of the evaluations


def test_plot_draws_the_runs_curves_by_final_distance(trained):
    output = zoo("plot", "--algo", "gcslnf", "--env", ENV, "-f", str(trained.parents[1]), cwd=trained)
    assert "sb3_gcslnf-PointMass-v0_1: final distance" in output
    assert (trained.parents[1] / "gcslnf_sb3_gcslnf-PointMass-v0_final_distance.png").stat().st_size > 0
    monitor = pd.read_csv(trained / "0.monitor.csv", skiprows=1)
    assert {"is_success", "distance"} <= set(monitor.columns) and len(monitor) == 10


def test_enjoy_runs_the_trained_agent_without_rendering(trained):
    output = zoo("enjoy", "--algo", "gcslnf", "--env", ENV, "-f", str(trained.parents[1]), "-n", "120", "--no-render",
                 cwd=trained)  # fmt: skip
    assert "Success rate" in output and "Mean episode length: 50.00" in output


def test_record_video_writes_a_video(trained):
    zoo("record_video", "--algo", "gcslnf", "--env", ENV, "-f", str(trained.parents[1]), "-n", "60", cwd=trained)
    videos = list((trained / "videos").glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 0


def test_optimize_minimises_the_final_distance_and_a_trial_trains_again(tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    zoo("optimize", "--algo", "gcslnf", "--env", ENV, "-n", "300", "--n-trials", "2", "--sampler", "random", "--pruner",
        "none", "--n-evaluations", "1", "--eval-episodes", "3", "-f", str(tmp_path), "--no-optim-plots", "--storage",
        storage, "--study-name", "test", cwd=tmp_path)  # fmt: skip
    report = pd.read_csv(next((tmp_path / "gcslnf").glob("report_*.csv")))
    assert len(report) == 2 and np.all(report["value"] < 0) and np.all(report["value"] > -3)  # minus a distance
    zoo("train", "--algo", "gcslnf", "--env", ENV, "-n", "120", "-f", str(tmp_path), "--storage", storage, "--study-name",
        "test", "--trial-id", "1", cwd=tmp_path)  # fmt: skip
    (saved,) = (tmp_path / "gcslnf").glob("*/sb3_gcslnf-PointMass-v0.zip")  # optimize leaves a run folder without a model
    model, params = GCSLNF.load(saved), report.iloc[1]  # rl-zoo3 ignores --trial-id 0 (it tests `if trial_id`)
    assert model.batch_size == 2 ** int(params["params_batch_size_pow"])
    assert model.distance.threshold == params["params_threshold"]


def test_a_subprocess_vec_env_trains(tmp_path):
    zoo("train", "--algo", "gcslnf", "--env", ENV, "--vec-env", "subproc", "-n", "240", "-f", str(tmp_path), *SMALL,
        "n_envs:2", cwd=tmp_path)  # fmt: skip
    model = GCSLNF.load(tmp_path / "gcslnf" / "sb3_gcslnf-PointMass-v0_1" / "sb3_gcslnf-PointMass-v0.zip")
    assert model.num_timesteps == 240 and model.n_envs == 2 and model._n_updates > 0


def test_help_exits_cleanly_and_names_every_command(capsys):
    main(["--help"])
    shown = capsys.readouterr().out
    assert all(command in shown for command in ("train", "enjoy", "record_video", "optimize", "plot"))


def test_unknown_commands_and_algorithms_are_refused():
    with pytest.raises(SystemExit, match=r"usage: python -m sb3_gcslnf\.zoo"):
        main(["play"])
    with pytest.raises(SystemExit, match="unknown --algo ppo2"):
        zoo_arguments("train", ["--algo", "ppo2"])
