"""Resuming from ``CheckpointCallback(save_replay_buffer=True)``: the newest whole checkpoint of a run."""

from __future__ import annotations

import pickle
import zipfile
from pathlib import Path
from typing import TypeVar

from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.type_aliases import GymEnv

Model = TypeVar("Model", bound=BaseAlgorithm)
# What a file cut short by a kill mid-write raises when loaded.
TRUNCATED = (EOFError, pickle.UnpicklingError, zipfile.BadZipFile, ValueError, OSError, RuntimeError)


def checkpoint_steps(folder: str | Path, name_prefix: str = "rl_model") -> list[int]:
    """The env steps of the model checkpoints in ``folder``, newest first."""
    names = (path.name.removeprefix(f"{name_prefix}_").removesuffix("_steps.zip") for path in Path(folder).glob("*.zip"))
    return sorted((int(name) for name in names if name.isdigit()), reverse=True)


def load_latest_checkpoint(
    model_class: type[Model], folder: str | Path, env: GymEnv, name_prefix: str = "rl_model"
) -> tuple[int, Model] | None:
    """The newest checkpoint whose model and replay buffer both load, as (env steps, model with its buffer),
    or None. A run killed while writing leaves its newest files cut short: those are skipped. Continue with
    ``model.learn(n, reset_num_timesteps=False)``; the buffer's unfinished episode is dropped with a warning."""
    folder = Path(folder)
    for steps in checkpoint_steps(folder, name_prefix):
        buffer_file = folder / f"{name_prefix}_replay_buffer_{steps}_steps.pkl"
        if not buffer_file.exists():
            continue
        try:
            model = model_class.load(folder / f"{name_prefix}_{steps}_steps.zip", env=env)
            model.load_replay_buffer(buffer_file)
        except TRUNCATED:
            continue
        return steps, model
    return None
