"""The standard-suite benchmark's runs: one column of the package's rl-zoo3 files trained on one of
gymnasium-robotics' goal tasks, its learning curve and final evaluation by the final distance to the goal, resumable
from checkpoints (``reproduction/benchmarks/standard_suite.py`` says what is measured and runs it)."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
import yaml
from rl_zoo3.exp_manager import ExperimentManager
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecNormalize

from gcslnf_reproduction.instruments.versions import versions
from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.common.checkpoints import latest_checkpoint, save_checkpoint, write_atomically
from sb3_gcslnf.zoo.launcher import HYPERPARAMS

TASKS = ("PointMaze_UMaze-v3", "FetchReach-v4", "PointMaze_Medium-v3")
ALGOS = ("gcslnf", "gcsl", "her_sac", "her_sac_learned")
BUDGETS = {"PointMaze_Medium-v3": 100_000}  # where the benchmark's budget is not the zoo's
EVAL_FREQ, CURVE_EPISODES, CURVE_SEED = 5_000, 30, 10_000
FINAL_EPISODES, FINAL_SEED = 100, 20_000
CHECKPOINT_FREQ = 10_000


def gcsl_warm_up(horizon: int) -> dict[str, int]:
    """GCSL's warm-up in the zoo's maze entries: about 10k env steps of random actions, in whole episodes."""
    return {"learning_starts": 10_000 // horizon * horizon}


# GCSL-NF's options measured on the mazes: name -> the settings that replace the entry's, given the task's T
VARIANTS: dict[str, Callable[[int], dict[str, Any]]] = {
    "unscaled": lambda _: {"policy_kwargs": {"normalize_inputs": False}, "distance_kwargs": {"normalize_inputs": False}},
    "action_l2": lambda _: {"policy_kwargs": {"action_l2": 1.0}},
    "pre_tanh_l2": lambda _: {"policy_kwargs": {"pre_tanh_l2": 1.0}},
    "clip": lambda _: {"policy_kwargs": {"actor_bound": "clip"}},
    "negatives4": lambda _: {"policy_kwargs": {"random_negatives": 4}},
    "noise02": lambda _: {"noise_type": "normal", "noise_std": 0.2},
    "geometric09": lambda _: {"future_discount": 0.9},
    "every_step": lambda _: {"train_freq": 1},
    "horizon_gamma": lambda horizon: {"gamma": 1 - 1 / horizon},  # eq. 4's weight over the whole episode
    # what the diagnosis suggests (maze_diagnosis.py): the actor imitating the hindsight actions as GCSL's does, alone,
    # with noise, with GCSL's random warm-up, and with both the warm-up and nearer hindsight goals
    "imitation1": lambda _: {"policy_kwargs": {"imitation_l2": 1.0}},
    "imitation1_noise02": lambda _: {"policy_kwargs": {"imitation_l2": 1.0}, "noise_type": "normal", "noise_std": 0.2},
    "random_start_imitation1": lambda horizon: {**gcsl_warm_up(horizon), "policy_kwargs": {"imitation_l2": 1.0}},
    "geometric09_random_start_imitation1": lambda horizon: {
        **gcsl_warm_up(horizon),
        "future_discount": 0.9,
        "policy_kwargs": {"imitation_l2": 1.0},
    },
}


def budget(env_id: str, algo: str) -> int:
    """The task's env steps: ``BUDGETS``, else the zoo entry's ``n_timesteps``."""
    entry = yaml.safe_load((HYPERPARAMS / f"{algo}.yml").read_text())[env_id]
    return BUDGETS.get(env_id, int(entry["n_timesteps"]))


def summary(metrics: dict[str, np.ndarray]) -> dict[str, Any]:
    """The means of an evaluation's metrics and its per-episode final distances."""
    return {**{key: float(values.mean()) for key, values in metrics.items()}, "distances": metrics["distance"].tolist()}


class CurveAndCheckpoint(BaseCallback):
    """Evaluates every ``EVAL_FREQ`` env steps into ``progress['curve']``; checkpoints every ``CHECKPOINT_FREQ``."""

    def __init__(self, eval_env: gym.Env, folder: Path, progress: dict[str, Any]):
        super().__init__()
        self.eval_env, self.folder, self.progress = eval_env, folder, progress
        self.started = (time.time(), time.process_time())

    def evaluate(self) -> None:
        metrics = evaluate_final_distance(self.model, self.eval_env, CURVE_EPISODES, seed=CURVE_SEED)
        self.progress["curve"].append({"steps": self.model.num_timesteps, **summary(metrics)})

    def account(self) -> None:
        """Add the wall and CPU seconds since the last account to the progress."""
        now = (time.time(), time.process_time())
        self.progress["wall_seconds"] += now[0] - self.started[0]
        self.progress["cpu_seconds"] += now[1] - self.started[1]
        self.started = now

    def _on_training_start(self) -> None:
        if not self.progress["curve"]:
            self.evaluate()

    def _on_step(self) -> bool:
        if self.model.num_timesteps % EVAL_FREQ == 0:
            self.evaluate()
        if self.model.num_timesteps % CHECKPOINT_FREQ == 0:
            self.account()
            save_checkpoint(self.model, self.folder, self.progress)  # type: ignore[arg-type]
        return True


def zoo_model(env_id: str, algo: str, seed: int, log_folder: Path, overrides: dict[str, Any]) -> BaseAlgorithm:
    """The model ``python -m sb3_gcslnf.zoo train --algo <algo> --env <env_id> --seed <seed>`` trains, with
    ``overrides`` in place of the entry's settings (its ``--hyperparams``)."""
    manager = ExperimentManager(argparse.Namespace(), algo, env_id, str(log_folder), seed=seed, log_interval=-1,
                                hyperparams=dict(overrides), verbose=0, config=str(HYPERPARAMS / f"{algo}.yml"))  # fmt: skip
    experiment = manager.setup_experiment()
    assert experiment is not None  # None only when optimising hyperparameters
    return experiment[0]


def resumed(model: BaseAlgorithm, folder: Path) -> tuple[BaseAlgorithm, dict[str, Any] | None]:
    """The newest whole checkpoint in ``folder`` (on the fresh model's env) and its progress, else the fresh model."""
    env = model.get_env()
    raw = env.venv if isinstance(env, VecNormalize) else env  # the checkpoint's statistics wrap it again
    found = latest_checkpoint(type(model), folder, raw, with_progress=True)  # type: ignore[arg-type]
    return (model, None) if found is None else (found.model, found.progress)


def commit() -> str:
    """The commit the benchmark runs from, with "+changes" when its tree differs from it."""
    here = Path(__file__).parent
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain"], cwd=here, capture_output=True, text=True).stdout.strip()
    return f"{head}+changes" if dirty else head


def run(env_id: str, algo: str, seed: int, results: Path, steps: int | None = None, variant: str = "") -> Path:
    """Train one column on one task (resuming a checkpoint), evaluate it, write its result file; return the file.
    ``variant``: a name of ``VARIANTS``, whose settings replace the zoo entry's ("": the entry as it is)."""
    if variant and variant not in VARIANTS:
        raise ValueError(f"unknown variant {variant!r}; the variants are {', '.join(VARIANTS)}")
    name = "__".join(filter(None, [algo, variant, f"seed{seed}"]))
    out = results / env_id / f"{name}.json"
    if out.exists():
        return out
    steps = steps or budget(env_id, algo)
    folder = results / ".checkpoints" / f"{env_id}__{name}"
    overrides = VARIANTS[variant](gym.spec(env_id).max_episode_steps or 0) if variant else {}
    th.set_num_threads(1)
    with tempfile.TemporaryDirectory() as log_folder:
        fresh = zoo_model(env_id, algo, seed, Path(log_folder), overrides)
        model, progress = resumed(fresh, folder)
        progress = progress or {"curve": [], "wall_seconds": 0.0, "cpu_seconds": 0.0}
        eval_env = gym.make(env_id)
        callback = CurveAndCheckpoint(eval_env, folder, progress)
        model.learn(steps - model.num_timesteps, callback=callback, reset_num_timesteps=False)
        callback.account()
        final = evaluate_final_distance(model, eval_env, FINAL_EPISODES, seed=FINAL_SEED)
    record = {"env": env_id, "algo": algo, "variant": variant, "overrides": repr(overrides), "seed": seed,
              "steps": steps, "final": summary(final), **progress,
              "commit": commit(), "versions": versions()}  # fmt: skip
    write_atomically(out, json.dumps(record, indent=1))
    shutil.rmtree(folder, ignore_errors=True)
    return out
