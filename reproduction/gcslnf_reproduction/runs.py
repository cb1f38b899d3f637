"""One run of the grid: an (algorithm, table row, seed) triple trained to the row's budget, evaluated every
``eval_freq`` env steps, checkpointed after each evaluation and written to one result file when done.

A run whose result file holds the current configuration (its hash) is never repeated; a result of another
configuration is stale: it is named, kept beside the new result under its hash, and rerun. A run killed mid-way
resumes from its last whole checkpoint of the same configuration and loses at most one eval interval, saying from
which step; a checkpoint of another configuration is removed and the run restarts, while a checkpoint whose progress
file is damaged or not a grid run's is moved aside and the one before it taken. One process at a time writes a run,
and every path it writes or removes is checked inside its results folder (``gcslnf_reproduction.paths``).
"""

from __future__ import annotations

import contextlib
import json
import time
import warnings
from pathlib import Path
from typing import Any

import gymnasium as gym
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

from gcslnf_reproduction.evaluation import evaluate
from gcslnf_reproduction.files import DamagedResult, RunLock, load_result, move_aside
from gcslnf_reproduction.identity import configuration, configuration_hash, differences
from gcslnf_reproduction.instruments.diagnostics import GoalDiagnostics
from gcslnf_reproduction.instruments.versions import versions
from gcslnf_reproduction.paths import check_name, inside, remove_tree
from gcslnf_reproduction.spec import FINAL_SEED, RunSpec, build_model
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.checkpoints import (
    checkpoint_files,
    checkpoint_steps,
    latest_checkpoint,
    save_checkpoint,
    write_atomically,
)
from sb3_gcslnf.common.torch_settings import configure_torch_for_small_networks

RESULT_FORMAT = 2  # 1: no configuration hash (``python -m gcslnf_reproduction migrate`` brings it to 2)


def finished_result(spec: RunSpec, results: Path, digest: str) -> tuple[dict[str, Any] | None, str]:
    """The run's result when it holds the configuration ``digest``, and a word on the file: "finished",
    "missing", "damaged: ..." (the file is moved aside: it does not parse, or a field is malformed, or its final
    evaluation lacks one of the row's metrics; see ``load_result``) or "stale: <the settings that differ>"."""
    path = spec.result_file(results)
    if not path.exists():
        return None, "missing"
    try:
        result = load_result(path)
    except DamagedResult as error:
        move_aside(path, str(error))
        return None, f"damaged: {error}"
    if result.get("configuration_hash") == digest:
        return result, "finished"
    if "configuration_hash" not in result:
        return None, f"stale: written in result format {result.get('format', 1)}, without a configuration hash"
    changed = differences(result["configuration"], configuration(spec))
    return None, "stale: " + ("; ".join(changed) if changed else "a setting outside the recorded ones")


def keep_stale(results: Path, path: Path, reason: str) -> None:
    """Keep a stale result beside the new one, as ``<name>.<its hash>.json``, saying so (a hash that is not a name
    keeps it as ``<name>.unnamed.json``)."""
    try:
        old = json.loads(path.read_text())
    except (OSError, ValueError):
        return
    digest = old.get("configuration_hash", "format1") if isinstance(old, dict) else "unnamed"
    try:
        check_name("configuration_hash", digest)
    except ValueError:
        digest = "unnamed"
    kept = inside(results, path.with_name(f"{path.stem}.{digest}.json"))
    path.replace(kept)
    warnings.warn(f"{path.name} was {reason}; kept as {kept.name}", stacklevel=2)


class EvaluateAndCheckpoint(BaseCallback):
    """Every ``eval_freq`` env steps: a point of the learning curve (the evaluation, the instruments of
    ``GoalDiagnostics`` and the package algorithms' latest training means, e.g. ``train/original_fraction``),
    then a checkpoint. The time spent here is kept apart, so that the run's steps/s counts
    training only (over all the processes that ran it)."""

    def __init__(self, spec: RunSpec, folder: Path, progress: dict[str, Any]):
        super().__init__()
        self.spec, self.folder, self.progress = spec, folder, progress
        self.env_id, self.env_kwargs = ROWS[spec.row].env_id, dict(spec.env_overrides)
        self.diagnostics = GoalDiagnostics(
            self.env_id, spec.eval_freq, spec.eval_episodes, seed=spec.curve_seed, env_kwargs=self.env_kwargs
        )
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
        curve = self.progress["curve"]
        ended = bool(curve) and curve[-1]["steps"] >= self.spec.steps  # collection may overshoot by train_freq - 1
        if ended or (self.num_timesteps % self.spec.eval_freq and self.num_timesteps < self.spec.steps):
            return True
        self.record_training_time()
        started = time.perf_counter()
        evaluation = evaluate(self.model, self.env_id, self.spec.eval_episodes, self.spec.curve_seed, self.env_kwargs)
        point = {**evaluation, **self.diagnostics.extras()}
        point.update({f"train/{key}": value for key, value in getattr(self.model, "last_train_means", {}).items()})
        self.progress["curve"].append({"steps": self.num_timesteps, "learn_seconds": self.progress["learn_seconds"], **point})
        self.progress["steps"] = self.num_timesteps
        assert isinstance(self.model, OffPolicyAlgorithm)
        save_checkpoint(self.model, self.folder, self.progress)
        self.evaluation_seconds += time.perf_counter() - started
        return True


# what every progress file of a grid run holds, and of which type
PROGRESS: dict[str, type | tuple[type, ...]] = {"configuration": dict, "configuration_hash": str, "steps": int,
                                                "steps_run": int, "curve": list, "learn_seconds": (int, float),
                                                "resumed_at": list}  # fmt: skip


def _progress_problem(path: Path, steps: int) -> str | None:
    """What makes the progress file of the checkpoint at ``steps`` not a grid run's (it does not parse, lacks a
    field, holds another step count), or None; a missing file is ``latest_checkpoint``'s to name."""
    try:
        progress = json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as error:
        return f"not valid JSON ({error})"
    if not isinstance(progress, dict):
        return f"not a grid run's progress (a {type(progress).__name__})"
    wrong = [key for key, kind in PROGRESS.items()
             if not isinstance(progress.get(key), kind) or isinstance(progress[key], bool)]  # fmt: skip
    if wrong:
        return f"not a grid run's progress (no {', '.join(wrong)} of the right type)"
    if progress["steps"] != steps:
        return f"it says {progress['steps']} steps, its files {steps}"
    return None


def _set_aside_foreign_progress(folder: Path) -> None:
    """Move aside (``move_aside``, with a warning) each progress file of ``folder`` that is not a grid run's, so
    that ``latest_checkpoint`` skips its checkpoint and takes the one before it."""
    for steps in checkpoint_steps(folder):
        path = checkpoint_files(folder, steps)["progress"]
        problem = _progress_problem(path, steps)
        if problem is not None:
            move_aside(path, problem)


def resume_or_start(spec: RunSpec, results: Path, current: dict[str, Any], digest: str) -> tuple[Any, dict[str, Any]]:
    """The model and progress of the newest whole checkpoint of this configuration, or a new model, with a warning
    that names the step it resumes from. A checkpoint of another configuration is removed (a resume never stitches
    two configurations), with a warning; one whose progress file is damaged or not a grid run's is moved aside."""
    entry = ALGORITHMS[spec.algo]
    folder = spec.checkpoint_folder(results)
    found = None
    if folder.exists():
        _set_aside_foreign_progress(folder)
        env = gym.make(ROWS[spec.row].env_id, **spec.env_kwargs)
        found = latest_checkpoint(entry.model_class, folder, env, with_progress=True)
        if found is None:
            warnings.warn(f"{folder} holds no whole checkpoint: {spec.name} restarts", stacklevel=2)
    if found is not None and found.progress is not None and found.progress.get("configuration_hash") != digest:
        changed = differences(found.progress.get("configuration", {}), current)
        warnings.warn(f"the checkpoint of {spec.name} is of another configuration ({'; '.join(changed)}): "
                      "it is removed and the run restarts", stacklevel=2)  # fmt: skip
        found = None
    if found is None:
        remove_tree(results, folder)
        progress = {"configuration": current, "configuration_hash": digest, "steps": 0, "steps_run": 0, "curve": [],
                    "learn_seconds": 0.0, "resumed_at": []}  # fmt: skip
        return build_model(spec), progress
    assert found.progress is not None
    warnings.warn(f"{spec.name} resumes from its checkpoint at {found.progress['steps']} of {spec.steps} steps",
                  stacklevel=2)  # fmt: skip
    found.progress["resumed_at"].append(found.progress["steps"])
    return found.model, found.progress


def _remove_empty(results: Path, folder: Path) -> None:
    """Remove ``folder`` (inside ``results``) when it is empty: no other run has checkpoints or a lock there."""
    with contextlib.suppress(OSError):
        inside(results, folder).rmdir()


def _remove_checkpoints(results: Path, folder: Path) -> None:
    """Remove the run's checkpoints, and the checkpoints' folder when no other run has any."""
    remove_tree(results, folder)
    _remove_empty(results, folder.parent)


def run(spec: RunSpec, results: Path) -> dict[str, Any]:
    """Train, evaluate and record ``spec`` (or resume it), returning its result; a finished run of the current
    configuration is read back. Raises ``RunLocked`` when another live process is running it.

    One ``learn`` call covers the whole budget (a resumed run continues it with ``reset_num_timesteps=False``),
    so schedules over training (W-GCSL's rising percentile) see the run's whole length.
    """
    lock_file = spec.lock_file(results)
    try:
        with RunLock(lock_file):
            return _run_locked(spec, results)
    finally:
        _remove_empty(results, lock_file.parent)  # no empty .locks/ left behind


def _run_locked(spec: RunSpec, results: Path) -> dict[str, Any]:
    """``run``, under the run's lock."""
    current = configuration(spec)
    digest = configuration_hash(current)
    finished, status = finished_result(spec, results, digest)  # after the lock: another writer may have finished it
    if finished is not None:
        return finished
    configure_torch_for_small_networks(1)
    folder = spec.checkpoint_folder(results)
    model, progress = resume_or_start(spec, results, current, digest)
    callback = EvaluateAndCheckpoint(spec, folder, progress)
    model.learn(spec.steps - model.num_timesteps, callback=callback, reset_num_timesteps=not progress["resumed_at"])
    assert spec.final_episodes is not None  # the spec resolves None to the row's
    result = {
        "format": RESULT_FORMAT,
        "configuration": current,
        "configuration_hash": digest,
        "final": evaluate(model, ROWS[spec.row].env_id, spec.final_episodes, FINAL_SEED, dict(spec.env_overrides)),
        "curve": progress["curve"],
        "learn_seconds": progress["learn_seconds"],
        "steps_per_second": progress["steps_run"] / max(progress["learn_seconds"], 1e-9),
        "updates": int(getattr(model, "_n_updates", 0)),
        "resumed_at_steps": progress["resumed_at"],
        "versions": versions(),
    }
    result_file = spec.result_file(results)
    if status.startswith("stale"):
        keep_stale(results, result_file, status)
    if spec.keep_model:
        result_file.parent.mkdir(parents=True, exist_ok=True)
        model.save(result_file.with_suffix(".zip"))
        if (normalization := model.get_vec_normalize_env()) is not None:
            normalization.save(str(result_file.with_suffix(".vecnormalize.pkl")))
    write_atomically(result_file, json.dumps(result, indent=1))
    _remove_checkpoints(results, folder)
    return result
