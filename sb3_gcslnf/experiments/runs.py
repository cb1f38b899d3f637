"""One run of the grid: an (algorithm, table row, seed) triple trained to the row's budget, evaluated every
``eval_freq`` env steps, checkpointed after each evaluation and written to one result file when done.

A finished run is never repeated (its result file exists); a run killed mid-way resumes from its last
checkpoint (model, replay buffer and the curve so far) and loses at most one eval interval.
"""

from __future__ import annotations

import inspect
import json
import os
import shutil
import time
from dataclasses import asdict, dataclass
from enum import Enum
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.diagnostics import GoalDiagnostics
from sb3_gcslnf.common.evaluation import evaluate_final_distance
from sb3_gcslnf.common.initial_bias import apply_initial_bias
from sb3_gcslnf.common.torch_settings import configure_torch_for_small_networks
from sb3_gcslnf.common.versions import versions
from sb3_gcslnf.envs import ENVIRONMENTS
from sb3_gcslnf.experiments.tables import ROWS

CURVE_SEED = 10_000  # the evaluation episodes' reset seeds: the same goals at every point of every curve
FINAL_SEED = 20_000


@dataclass(frozen=True)
class RunSpec:
    """What one run is.

    :param algo: a name of ``sb3_gcslnf.ALGORITHMS``.
    :param row: a name of ``sb3_gcslnf.experiments.tables.ROWS``.
    :param seed: the model's seed.
    :param steps: env steps (the row's budget).
    :param eval_freq: env steps between two points of the learning curve (and two checkpoints).
    :param eval_episodes: greedy episodes per point of the curve.
    :param final_episodes: greedy episodes of the final evaluation.
    :param variant: the name of a sweep's setting ("": the defaults).
    :param overrides: the variant's constructor arguments, as (name, value) pairs.
    :param keep_model: also save the trained model beside the result file (``<name>.zip``), for figures that
        need the networks (the distance heatmaps of section 6).
    """

    algo: str
    row: str
    seed: int
    steps: int
    eval_freq: int = 2_500
    eval_episodes: int = 20
    final_episodes: int = 100
    variant: str = ""
    overrides: tuple[tuple[str, Any], ...] = ()
    keep_model: bool = False

    @property
    def label(self) -> str:
        """The algorithm and its variant, e.g. ``gcslnf`` or ``gcslnf-batch512``."""
        return f"{self.algo}-{self.variant}" if self.variant else self.algo

    @property
    def name(self) -> str:
        return f"{self.row}__{self.label}__seed{self.seed}"

    def result_file(self, results: Path) -> Path:
        return results / self.row / f"{self.name}.json"

    def checkpoint_folder(self, results: Path) -> Path:
        return results / ".checkpoints" / self.name


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file, so a kill never leaves it half written."""
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(text)
    os.replace(temporary, path)


def build_model(spec: RunSpec) -> BaseAlgorithm:
    """The algorithm with its paper defaults (and the row's exceptions) on the row's env; the initial bias
    applied where the row asks."""
    entry, row = ALGORITHMS[spec.algo], ROWS[spec.row]
    env = gym.make(row.env_id, **entry.env_kwargs)
    model = entry.make(env, seed=spec.seed, **{**row.algorithm_kwargs.get(spec.algo, {}), **dict(spec.overrides)})
    if row.initial_bias:
        action = ENVIRONMENTS[row.env_id].initial_bias_action
        assert action is not None, f"{row.env_id} names no initial-bias action"
        apply_initial_bias(model, action)
    return model


def configuration(spec: RunSpec, model: BaseAlgorithm) -> dict[str, Any]:
    """The run's exact configuration: the spec, the env, and every constructor argument of the model."""
    parameters = inspect.signature(type(model).__init__).parameters
    hyperparameters = {name: _plain(getattr(model, name)) for name in parameters if name not in ("self", "env", "policy")
                       and not name.startswith("_") and hasattr(model, name)}  # fmt: skip
    entry = ALGORITHMS[spec.algo]
    return {**_plain(asdict(spec)), "env_id": ROWS[spec.row].env_id, "env_kwargs": entry.env_kwargs,
            "model_class": entry.model_class.__name__, "hyperparameters": hyperparameters}  # fmt: skip


def _plain(value: Any) -> Any:
    """A JSON-friendly form of a hyperparameter (classes by name, objects by their repr)."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, (list, tuple)):
        return [_plain(item) for item in value]
    if isinstance(value, dict):
        return {str(key): _plain(item) for key, item in value.items()}
    return getattr(value, "__name__", repr(value))


def evaluate(
    model: BaseAlgorithm, env_id: str, episodes: int, seed: int, env_kwargs: dict[str, Any] | None = None
) -> dict[str, float]:
    """Mean final ``distance``, every ``*_distance`` and the success rate over ``episodes`` greedy episodes."""
    env = make_vec_env(env_id, n_envs=1, seed=seed, env_kwargs=env_kwargs)
    try:
        finals = evaluate_final_distance(model, env, n_episodes=episodes)
    finally:
        env.close()
    return {key: float(np.mean(values)) for key, values in finals.items()}


class Checkpoint:
    """The state of a run between two evaluations: model, buffer and the run's progress, under one folder.
    ``progress.json`` is written last and names the steps of the model and buffer files it belongs to."""

    def __init__(self, folder: Path):
        self.folder = folder

    def load(self, spec: RunSpec) -> tuple[BaseAlgorithm, dict[str, Any]] | None:
        progress_file = self.folder / "progress.json"
        if not progress_file.exists():
            return None
        progress = json.loads(progress_file.read_text())
        entry = ALGORITHMS[spec.algo]
        env = gym.make(ROWS[spec.row].env_id, **entry.env_kwargs)
        model = entry.model_class.load(self.folder / f"model_{progress['steps']}.zip", env=env)
        model.load_replay_buffer(self.folder / f"buffer_{progress['steps']}.pkl")
        return model, progress

    def save(self, model: BaseAlgorithm, progress: dict[str, Any]) -> None:
        steps = progress["steps"]
        self.folder.mkdir(parents=True, exist_ok=True)
        model.save(self.folder / f"model_{steps}.zip")
        model.save_replay_buffer(self.folder / f"buffer_{steps}.pkl")
        write_atomically(self.folder / "progress.json", json.dumps(progress))
        for old in self.folder.glob("*_*.*"):
            if old.stem.rsplit("_", 1)[1] != str(steps):
                old.unlink()

    def remove(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)


class EvaluateAndCheckpoint(BaseCallback):
    """Every ``eval_freq`` env steps: a point of the learning curve (the evaluation, the instruments of
    ``GoalDiagnostics`` and the package algorithms' latest training means, e.g. ``train/original_fraction``),
    then a checkpoint. The time spent here is kept apart, so that the run's steps/s counts
    training only (over all the processes that ran it)."""

    def __init__(self, spec: RunSpec, checkpoint: Checkpoint, progress: dict[str, Any]):
        super().__init__()
        self.spec, self.checkpoint, self.progress = spec, checkpoint, progress
        self.env_id = ROWS[spec.row].env_id
        self.diagnostics = GoalDiagnostics(self.env_id, spec.eval_freq, spec.eval_episodes, seed=CURVE_SEED)
        self.evaluation_seconds = 0.0
        self.started, self.first_step = time.perf_counter(), 0
        self.seconds_before, self.steps_before = progress["learn_seconds"], progress["steps_run"]

    def _on_training_start(self) -> None:
        self.started, self.first_step = time.perf_counter(), self.num_timesteps
        self.diagnostics.init_callback(self.model)

    def record_training_time(self) -> None:
        """Training seconds and env steps of every process so far, into the progress."""
        self.progress["learn_seconds"] = self.seconds_before + time.perf_counter() - self.started - self.evaluation_seconds
        self.progress["steps_run"] = self.steps_before + self.num_timesteps - self.first_step

    def _on_step(self) -> bool:
        if self.num_timesteps % self.spec.eval_freq and self.num_timesteps < self.spec.steps:
            return True
        self.record_training_time()
        started = time.perf_counter()
        point = {**evaluate(self.model, self.env_id, self.spec.eval_episodes, CURVE_SEED), **self.diagnostics.extras()}
        point.update({f"train/{key}": value for key, value in getattr(self.model, "last_train_means", {}).items()})
        self.progress["curve"].append({"steps": self.num_timesteps, "learn_seconds": self.progress["learn_seconds"], **point})
        self.progress["steps"] = self.num_timesteps
        self.checkpoint.save(self.model, self.progress)
        self.evaluation_seconds += time.perf_counter() - started
        return True


def run(spec: RunSpec, results: Path) -> dict[str, Any]:
    """Train, evaluate and record ``spec`` (or resume it), returning its result; a finished run is read back.

    One ``learn`` call covers the whole budget (a resumed run continues it with ``reset_num_timesteps=False``),
    so schedules over training (W-GCSL's rising percentile) see the run's whole length.
    """
    result_file = spec.result_file(results)
    if result_file.exists():
        return json.loads(result_file.read_text())
    configure_torch_for_small_networks(1)
    checkpoint = Checkpoint(spec.checkpoint_folder(results))
    resumed = checkpoint.load(spec)
    if resumed is None:
        model = build_model(spec)
        progress: dict[str, Any] = {"steps": 0, "steps_run": 0, "curve": [], "learn_seconds": 0.0, "resumed_at": []}
    else:
        model, progress = resumed
        progress["resumed_at"].append(progress["steps"])
    callback = EvaluateAndCheckpoint(spec, checkpoint, progress)
    model.learn(spec.steps - model.num_timesteps, callback=callback, reset_num_timesteps=resumed is None)
    result = {
        "configuration": configuration(spec, model),
        "final": evaluate(model, ROWS[spec.row].env_id, spec.final_episodes, FINAL_SEED),
        "curve": progress["curve"],
        "learn_seconds": progress["learn_seconds"],
        "steps_per_second": progress["steps_run"] / max(progress["learn_seconds"], 1e-9),
        "updates": int(getattr(model, "_n_updates", 0)),
        "resumed_at_steps": progress["resumed_at"],
        "versions": versions(),
    }
    if spec.keep_model:
        model.save(result_file.with_suffix(".zip"))
    write_atomically(result_file, json.dumps(result, indent=1))
    checkpoint.remove()
    return result
