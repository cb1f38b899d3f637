"""Checkpoints a run resumes from: ``CheckpointCallback(save_replay_buffer=True)``'s files, and the experiment
grid's, which add a progress file. The newest whole checkpoint is loaded; a damaged one is skipped with a
warning naming its file."""

from __future__ import annotations

import json
import os
import pickle
import tempfile
import warnings
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Generic, TypeVar

from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.type_aliases import GymEnv
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

Model = TypeVar("Model", bound=BaseAlgorithm)
# What a replay buffer file cut short by a kill mid-write raises when unpickled.
TRUNCATED_PICKLE = (EOFError, pickle.UnpicklingError)


@dataclass(frozen=True)
class Checkpoint(Generic[Model]):
    """A loaded checkpoint: its env steps, the model with its replay buffer, and its progress file (or None)."""

    steps: int
    model: Model
    progress: dict[str, Any] | None


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file of its own (a unique name in the same folder), so that
    a kill never leaves ``path`` half written and two writers never share a temporary file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(descriptor, "w") as file:
            file.write(text)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def checkpoint_files(folder: Path, steps: int, name_prefix: str = "rl_model") -> dict[str, Path]:
    """The files of the checkpoint at ``steps``, named as ``CheckpointCallback`` names them (and the progress);
    the ``VecNormalize`` statistics exist only for a model that trains through one."""
    return {
        "model": folder / f"{name_prefix}_{steps}_steps.zip",
        "buffer": folder / f"{name_prefix}_replay_buffer_{steps}_steps.pkl",
        "normalization": folder / f"{name_prefix}_vecnormalize_{steps}_steps.pkl",
        "progress": folder / f"{name_prefix}_progress_{steps}_steps.json",
    }


def with_normalization(env: GymEnv, statistics: Path) -> GymEnv:
    """``env`` through the ``VecNormalize`` saved at ``statistics`` (as the model trained), or ``env`` itself when
    no such file exists (a model that trains on the raw env)."""
    if not statistics.exists():
        return env
    return VecNormalize.load(str(statistics), BaseAlgorithm._wrap_env(env) if not isinstance(env, VecEnv) else env)


def checkpoint_steps(folder: str | Path, name_prefix: str = "rl_model") -> list[int]:
    """The env steps of the model checkpoints in ``folder``, newest first."""
    names = (path.name.removeprefix(f"{name_prefix}_").removesuffix("_steps.zip") for path in Path(folder).glob("*.zip"))
    return sorted((int(name) for name in names if name.isdigit()), reverse=True)


def save_checkpoint(
    model: OffPolicyAlgorithm, folder: Path, progress: dict[str, Any], keep: int = 2, name_prefix: str = "rl_model"
) -> None:
    """Save the model, its replay buffer, its ``VecNormalize`` statistics (if it has them) and then ``progress``
    (written last, so a progress file means a whole checkpoint) at the model's env steps; keep the ``keep`` newest
    checkpoints, so a damaged one has one before it."""
    folder.mkdir(parents=True, exist_ok=True)
    files = checkpoint_files(folder, model.num_timesteps, name_prefix)
    model.save(files["model"])
    model.save_replay_buffer(files["buffer"])
    normalization = model.get_vec_normalize_env()
    if normalization is not None:
        normalization.save(str(files["normalization"]))
    write_atomically(files["progress"], json.dumps(progress))
    for steps in checkpoint_steps(folder, name_prefix)[keep:]:
        for path in checkpoint_files(folder, steps, name_prefix).values():
            path.unlink(missing_ok=True)


def _damage(files: dict[str, Path], with_progress: bool) -> str | None:
    """What is wrong with a checkpoint's files before loading them (missing, a zip cut short), or None."""
    needed = ["model", "buffer", "progress"] if with_progress else ["model", "buffer"]
    for kind in needed:
        if not files[kind].exists():
            return f"{files[kind].name} is missing"
    try:
        with zipfile.ZipFile(files["model"]) as archive:
            broken = archive.testzip()
    except (zipfile.BadZipFile, OSError) as error:
        return f"{files['model'].name} is damaged ({error})"
    return f"{files['model'].name} is damaged (bad member {broken})" if broken else None


def _load_as(model_class: type[Model], path: Path, env: GymEnv) -> Model:
    """``model_class.load``, with a TypeError naming the file and the class where the file holds another algorithm's
    model (SB3 fails inside its loader then, on a parameter or attribute the class lacks)."""
    try:
        return model_class.load(path, env=env)
    except (KeyError, AttributeError, RuntimeError) as error:
        raise TypeError(
            f"{path} does not load as a {model_class.__name__} ({type(error).__name__}: {error}): was it saved by "
            "another algorithm? Load it with the class that saved it"
        ) from error


def latest_checkpoint(
    model_class: type[Model], folder: str | Path, env: GymEnv, name_prefix: str = "rl_model", with_progress: bool = False
) -> Checkpoint[Model] | None:
    """The newest checkpoint in ``folder`` whose files are whole, or None. A checkpoint with a missing or damaged
    file (a kill mid-write) is skipped with a warning naming the file; errors that are not damage, such as an
    ``env`` whose spaces differ from the model's or a checkpoint of another algorithm (a TypeError), are raised.
    ``with_progress``: the grid's checkpoints, which also need their progress file."""
    folder = Path(folder)
    for steps in checkpoint_steps(folder, name_prefix):
        files = checkpoint_files(folder, steps, name_prefix)
        damage = _damage(files, with_progress)
        progress = None
        if damage is None and with_progress:
            try:
                progress = json.loads(files["progress"].read_text())
            except ValueError as error:
                damage = f"{files['progress'].name} is damaged ({error})"
        if damage is None:
            model = _load_as(model_class, files["model"], with_normalization(env, files["normalization"]))
            try:
                model.load_replay_buffer(files["buffer"])  # type: ignore[attr-defined]
            except TRUNCATED_PICKLE as error:
                damage = f"{files['buffer'].name} is damaged ({type(error).__name__}: {error})"
        if damage is not None:
            warnings.warn(f"skipped the checkpoint at {steps} steps in {folder}: {damage}", stacklevel=2)
            continue
        return Checkpoint(steps, model, progress)
    return None


def load_latest_checkpoint(
    model_class: type[Model], folder: str | Path, env: GymEnv, name_prefix: str = "rl_model"
) -> tuple[int, Model] | None:
    """The newest checkpoint whose model and replay buffer both load, as (env steps, model with its buffer),
    or None. A run killed while writing leaves its newest files cut short: those are skipped, with a warning.
    An ``env`` whose spaces differ from the model's raises SB3's ValueError. Continue with
    ``model.learn(n, reset_num_timesteps=False)``; the buffer's unfinished episode is dropped with a warning."""
    found = latest_checkpoint(model_class, folder, env, name_prefix)
    return None if found is None else (found.steps, found.model)
