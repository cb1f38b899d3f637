"""What a run is, in full: its resolved configuration, and a hash of the parts that change its results.

The configuration holds the spec (budget, evaluation, seeds), the env's constructor arguments after its defaults
resolve, every constructor argument of the model, its policy, its replay buffer and its distance, read off the
built model, so that a default changed anywhere gives another hash, and the behaviour versions of the env and the
algorithm (``behaviour.py``), so that a change of their code does too. Two result files with the same hash
come from the same configuration; ``run`` counts a result as finished only when its hash is the current one.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import json
import subprocess
from dataclasses import asdict, replace
from enum import Enum
from pathlib import Path
from typing import Any

import gymnasium as gym
from gymnasium.envs.registration import load_env_creator
from stable_baselines3.common.base_class import BaseAlgorithm

import sb3_gcslnf
from gcslnf_reproduction.behaviour import ALGORITHM_VERSIONS, ENV_VERSIONS
from gcslnf_reproduction.spec import FINAL_SEED, RunSpec, build_model
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.common.initial_bias import apply_initial_bias
from sb3_gcslnf.envs import ENVIRONMENTS

#: configuration keys (at any depth) that are recorded but cannot change a run's results, so are not hashed
NOT_HASHED = frozenset(
    {"variant", "keep_model", "package_version", "git_commit", "device", "verbose", "tensorboard_log", "render_mode",
     "stats_window_size"}
)  # fmt: skip
#: settings added after results existed, each with the value that reproduces the earlier behaviour: model class
#: ("*": every one) -> dotted path into the configuration ("hyperparameters.<name>", "env.<name>", ...) -> value. A
#: setting at that value is left out of the hash, so adding an option off by default leaves every earlier result
#: current, and moving its default away from that value makes them stale. Add an entry with every such option.
NEUTRAL_SETTINGS: dict[str, dict[str, Any]] = {
    "*": {
        "env_overrides": [],  # the env reading of a run (RunSpec.env_overrides), none before
        # the LiDAR and pusher readings, at the one reading each env had before
        "env.start": "uniform",
        "env.goal_heading": "quarter",
        "env.max_range": None,
        "env.position_unit": None,
        "env.puck_region": "inside",
        "env.ee_size": 0.0,
        "env.goal_region": None,
        "env.observation": "scan",  # LiDAR's scan, its only observation before the pose reading
        # the behaviour versions of the run's env and algorithm (``behaviour.py``): 1, the code the runs before them had
        "env_behaviour": 1,
        "algorithm_behaviour": 1,
    },
    "GCSL": {"hyperparameters.future_discount": None},  # uniform hindsight offsets, GCSL's only reading before
    "GCSLNF": {  # the continuous variant's options: inputs unscaled, tanh actor without penalty
        "policy.normalize_inputs": False,
        "policy.pre_tanh_l2": 0.0,
        "policy.actor_bound": "tanh",
        "policy.imitation_l2": 0.0,
        "distance.normalize_inputs": False,
        # the algorithm's default for both, False where the spaces are bounded (recorded among its kwargs)
        "hyperparameters.policy_kwargs.normalize_inputs": False,
        "hyperparameters.distance_kwargs.normalize_inputs": False,
    },
}

#: classes whose code moved into another without a change of behaviour (the same parameters, bit for bit, after a
#: fixed-seed run before and after the move): model class -> the class's name now -> its name before. Where a
#: configuration names its replay buffer's class, the hash reads the name as the one before, so that the runs of
#: before stay current.
MOVED_CLASSES: dict[str, dict[str, str]] = {
    "WGCSL": {"GoalTransitionBuffer": "EpisodeReplayBuffer"},  # TD transitions in a buffer of their own
    "HerA2C": {"HerA2CReplayBuffer": "EpisodeReplayBuffer"},  # the behaviour log-probabilities in HER A2C's own buffer
}
CLASS_PATHS = ("hyperparameters.replay_buffer_class", "replay_buffer.class")

#: the settings of a VecNormalize that change results
NORMALIZATION_SETTINGS = ("norm_obs", "norm_reward", "norm_obs_keys", "clip_obs", "clip_reward", "gamma", "epsilon")


def plain(value: Any) -> Any:
    """A JSON-friendly form of a setting (classes and functions by name, other objects by their repr)."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, (list, tuple)):
        return [plain(item) for item in value]
    if isinstance(value, dict):
        return {str(key): plain(item) for key, item in value.items()}
    return getattr(value, "__name__", repr(value))


def resolved_arguments(function: Any, given: dict[str, Any]) -> dict[str, Any]:
    """The keyword arguments ``function`` runs with: its signature's defaults, replaced by ``given``. A class's
    ``__init__`` that passes ``**kwargs`` on takes the defaults of its bases' ``__init__`` too."""
    is_class = inspect.isclass(function)
    functions = [cls.__init__ for cls in function.__mro__ if "__init__" in vars(cls)] if is_class else [function]
    resolved: dict[str, Any] = {}
    for each in reversed(functions):  # the most derived last, so that its defaults win
        parameters = inspect.signature(each).parameters.values()
        resolved.update({p.name: p.default for p in parameters if p.default is not p.empty and not p.name.startswith("_")})
        if not any(p.kind is p.VAR_KEYWORD for p in parameters):
            resolved = {p.name: resolved[p.name] for p in parameters if p.name in resolved}
    return plain({**resolved, **given})


def built_arguments(instance: Any, given: dict[str, Any]) -> dict[str, Any]:
    """The resolved constructor arguments of a built ``instance``: ``resolved_arguments`` of its class, each read
    off the instance where it keeps an attribute of that name (where a None default became a value)."""
    resolved = resolved_arguments(type(instance), given)
    read = {name: plain(getattr(instance, name, value)) for name, value in resolved.items()}
    return {"class": type(instance).__name__, **read}


def env_configuration(env_id: str, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The env's constructor arguments after its registration's and its signature's defaults resolve."""
    spec = gym.spec(env_id)
    creator = load_env_creator(spec.entry_point) if isinstance(spec.entry_point, str) else spec.entry_point
    return {**resolved_arguments(creator, {**spec.kwargs, **env_kwargs}), "max_episode_steps": spec.max_episode_steps}


def model_configuration(model: BaseAlgorithm) -> dict[str, Any]:
    """Every constructor argument of ``model`` (read off the built model, so "auto" and the like are resolved),
    with the resolved arguments of its policy, replay buffer and (GCSL-NF) distance."""
    parameters = inspect.signature(type(model).__init__).parameters
    hyperparameters = {name: plain(getattr(model, name)) for name in parameters
                       if name not in ("self", "env", "policy") and not name.startswith("_")
                       and hasattr(model, name)}  # fmt: skip
    parts = {"policy": (model.policy, model.policy_kwargs)}
    for part in ("replay_buffer", "distance"):  # GCSL-NF has a distance
        instance = getattr(model, part, None)
        if instance is not None:
            parts[part] = (instance, getattr(model, f"{part}_kwargs", None) or {})
    nested = {key: built_arguments(instance, given) for key, (instance, given) in parts.items()}
    normalization = model.get_vec_normalize_env()
    if normalization is not None:  # the env's VecNormalize (rl-zoo3's ``normalize: True``); absent for the others
        nested["normalization"] = {name: plain(getattr(normalization, name)) for name in NORMALIZATION_SETTINGS}
    return {"model_class": type(model).__name__, "hyperparameters": hyperparameters, **nested}


@functools.cache
def git_commit() -> str | None:
    """The commit of the package's checkout (``+dirty`` with uncommitted changes), or None outside a git checkout."""
    folder = Path(sb3_gcslnf.__file__).parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=folder, capture_output=True, text=True, timeout=10)
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", "."], cwd=folder,
                                capture_output=True, text=True, timeout=10)  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    if commit.returncode != 0:
        return None
    return commit.stdout.strip() + ("+dirty" if status.stdout.strip() else "")


_MODEL_CONFIGURATIONS: dict[str, str] = {}  # (algo, row, overrides) -> model_configuration, as JSON


def _model_configuration_of(spec: RunSpec) -> dict[str, Any]:
    """``model_configuration`` of a model built for ``spec``, cached per (algo, row, overrides): the configuration
    of every seed of a cell is the same but for the seed."""
    key = json.dumps([spec.algo, spec.row, plain(spec.overrides)])
    if key not in _MODEL_CONFIGURATIONS:
        model = build_model(replace(spec, seed=0), initial_bias=False)
        _MODEL_CONFIGURATIONS[key] = json.dumps(model_configuration(model))
    built = json.loads(_MODEL_CONFIGURATIONS[key])
    built["hyperparameters"]["seed"] = spec.seed
    return built


def _initial_bias(env_id: str) -> dict[str, Any]:
    """The initial-bias protocol's settings: its action and the defaults of ``apply_initial_bias``."""
    return {"action": ENVIRONMENTS[env_id].initial_bias_action, **resolved_arguments(apply_initial_bias, {})}


def configuration(spec: RunSpec) -> dict[str, Any]:
    """The run's full resolved configuration."""
    row = ROWS[spec.row]
    return {
        **plain(asdict(spec)),
        "curve_seed": spec.curve_seed,
        "final_seed": FINAL_SEED,
        "env_id": row.env_id,
        "env_kwargs": plain(spec.env_kwargs),
        "env": env_configuration(row.env_id, spec.env_kwargs),
        "initial_bias": _initial_bias(row.env_id) if row.initial_bias else False,
        "env_behaviour": ENV_VERSIONS.get(row.env_id, 1),  # one registered since the table was made: its first
        "algorithm_behaviour": ALGORITHM_VERSIONS.get(spec.algo, 1),
        **_model_configuration_of(spec),
        "package_version": sb3_gcslnf.__version__,
        "git_commit": git_commit(),
    }


def current_configuration(recorded: dict[str, Any]) -> dict[str, Any] | None:
    """The configuration that a result's recorded spec has with the current code, or None when that spec no
    longer builds (an algorithm, row or override that is gone)."""
    try:
        return configuration(RunSpec.of(recorded))
    except (ValueError, TypeError, KeyError):
        return None


def hashed_part(value: Any, neutral: dict[str, Any] | None = None, path: str = "", moved: dict[str, str] | None = None) -> Any:
    """``value`` without the keys of ``NOT_HASHED`` (at any depth) and the settings at their neutral values
    (``NEUTRAL_SETTINGS`` of every model class and of the configuration's own), its buffer class by the name it had
    (``MOVED_CLASSES``)."""
    if neutral is None:
        model_class = value.get("model_class", "") if isinstance(value, dict) else ""
        neutral = {**NEUTRAL_SETTINGS.get("*", {}), **NEUTRAL_SETTINGS.get(model_class, {})}
        moved = MOVED_CLASSES.get(model_class, {})
    if isinstance(value, dict):
        kept = {}
        for key, item in value.items():
            inner = f"{path}{key}"
            if key not in NOT_HASHED and not (inner in neutral and neutral[inner] == item):
                kept[key] = hashed_part(item, neutral, inner + ".", moved)
        return kept
    if isinstance(value, list):
        return [hashed_part(item, neutral, path, moved) for item in value]
    return (moved or {}).get(value, value) if path.rstrip(".") in CLASS_PATHS else value


def configuration_hash(configuration: dict[str, Any]) -> str:
    """A short hash of the parts of ``configuration`` that change results."""
    text = json.dumps(hashed_part(configuration), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def unseeded(configuration: dict[str, Any]) -> dict[str, Any]:
    """``configuration`` with its seed left out: what every seed of one configuration (a table cell) shares."""
    return {**configuration, "seed": None, "hyperparameters": {**configuration.get("hyperparameters", {}), "seed": None}}


def cell_hash(configuration: dict[str, Any]) -> str:
    """``configuration_hash`` of the unseeded configuration: the same for every seed of a table cell."""
    return configuration_hash(unseeded(configuration))


def _flat(value: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(value, dict):
        return {key: item for name, inner in value.items() for key, item in _flat(inner, f"{prefix}{name}.").items()}
    return {prefix.rstrip("."): value}


def differences(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """The hashed settings that differ, as "train_freq [1, 'step'] -> [4, 'step']" (hyperparameters by their
    name alone, nested parts by their path); a setting one side lacks shows as "missing"."""
    before, after = _flat(hashed_part(old)), _flat(hashed_part(new))
    changed = []
    for key in sorted(before.keys() | after.keys()):
        if before.get(key, "missing") != after.get(key, "missing"):
            name = key.removeprefix("hyperparameters.")
            changed.append(f"{name} {before.get(key, 'missing')} -> {after.get(key, 'missing')}")
    return changed
