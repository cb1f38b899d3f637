"""The rl-zoo3 files ``sb3_gcslnf/zoo/hyperparams/<algo>.yml`` (shipped inside the package), generated from the
registries with the paper's settings.

One entry per registered env id that the algorithm supports: the package's algorithms at their constructors'
defaults (the paper's settings, and the measured choices where it is silent) with the env's first table row's
exceptions, the HER baselines at their helpers'
(rl-zoo3's own for the extra columns ``her_dqn_tuned`` and ``her_tqc``),
the row's step budget as ``n_timesteps``, and ``monitor_kwargs`` so that rl-zoo3's ``monitor.csv`` and
success rate see ``is_success`` and ``distance``. Strings that rl-zoo3 evaluates name only what its
``exp_manager`` module can see (``nn``, ``HerReplayBuffer``, and ``LearnedRewardHerReplayBuffer``, which the
launcher adds to it).

    python -m sb3_gcslnf.zoo.hyperparams [--out FOLDER]   # rewrites the files (default: the package's)
"""

from __future__ import annotations

import argparse
import copy
import functools
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import yaml
from torch import nn

from gcslnf_reproduction.identity import resolved_arguments
from gcslnf_reproduction.tables import ROWS, TableRow
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH
from sb3_gcslnf.distances import DISTANCES
from sb3_gcslnf.envs import ENVIRONMENTS
from sb3_gcslnf.her import (
    her_ddpg_kwargs,
    her_ddpg_learned_reward_kwargs,
    her_dqn_kwargs,
    her_dqn_learned_reward_kwargs,
    her_dqn_tuned_kwargs,
    her_tqc_kwargs,
)
from sb3_gcslnf.her.her import TQC_ENTRIES

MONITOR = "dict(info_keywords=('is_success', 'distance'))"
# The constructor arguments an entry of the package's algorithms lists, in this order, each at its constructor's
# default: the files restate no default by hand, so a changed default changes its file (and the test that checks it).
LISTED = ("learning_rate", "batch_size", "buffer_size", "learning_starts", "train_freq", "gradient_steps", "random_episodes",
          "gamma", "tau", "alpha", "beta_plus", "beta_original", "future_discount", "clip_max", "max_percentile",
          "low_weight", "relabel_fraction", "reward_type", "ent_coef", "importance_clip", "normalize_advantage",
          "logsumexp_coef", "distance_class", "distance_kwargs")  # fmt: skip
# The HER baselines: T -> the helper's keyword arguments (DDPG's noise object is built for 4 action dimensions;
# rl-zoo3 rebuilds it for the env's from noise_type and noise_std).
HER_SETTINGS: dict[str, Callable[[int], dict[str, Any]]] = {
    "her_dqn": her_dqn_kwargs,
    "her_ddpg": functools.partial(her_ddpg_kwargs, 4),
    "her_dqn_tuned": her_dqn_tuned_kwargs,
    "her_tqc": her_tqc_kwargs,
    "her_dqn_learned": her_dqn_learned_reward_kwargs,
    "her_ddpg_learned": functools.partial(her_ddpg_learned_reward_kwargs, 4),
}
# Where each file's settings come from, for its header (default: the paper's).
ORIGINS = {"her_dqn_tuned": "rl-zoo3's tuned DQN settings (its LunarLander-v3), an extra column beside the paper's",
           "her_tqc": "rl-zoo3's TQC settings for Fetch (its FetchReach-v1 entry where the agent reaches a goal, its "
                      "FetchPush-v1 entry on Fetch Push), an extra column beside the paper's",
           "her_dqn_learned": "the paper's HER DQN rewarded by the learned distance p_phi, an extra column",
           "her_ddpg_learned": "the paper's HER DDPG rewarded by the learned distance p_phi, an extra column"}  # fmt: skip
PAPERS = "the paper's (appendix A, B)"


def first_row(env_id: str) -> TableRow:
    """The first table row on ``env_id``: its budget and its exceptions are the env's entry's."""
    return next(row for row in ROWS.values() if row.env_id == env_id)


def her_helper(name: str, env_id: str) -> tuple[Callable[[int], dict[str, Any]], bool]:
    """The HER baseline's settings on ``env_id`` (T -> its keyword arguments) and whether it normalises: TQC's
    rl-zoo3 entry is the one the first table row on the env names (``TableRow.algorithm_kwargs``)."""
    if name != "her_tqc":
        return HER_SETTINGS[name], False
    return TQC_ENTRIES[first_row(env_id).algorithm_kwargs.get(name, {}).get("entry", "FetchPush")]


def action_space_of(env_id: str) -> gym.spaces.Space:
    """The action space of a registered env, without building Fetch (whose gymnasium-robotics may be missing)."""
    if ENVIRONMENTS[env_id].extra == "robotics":
        return gym.spaces.Box(-1.0, 1.0, shape=(4,))
    return gym.make(env_id).action_space


def python_text(value: Any) -> str:
    """``value`` as the Python text rl-zoo3 evaluates: dicts as ``dict(key=...)``, torch layers as ``nn.<Name>``."""
    if isinstance(value, dict):
        return "dict(" + ", ".join(f"{key}={python_text(item)}" for key, item in value.items()) + ")"
    if isinstance(value, type) and issubclass(value, nn.Module):
        return f"nn.{value.__name__}"
    return repr(value)


def her_settings(name: str, env_id: str) -> dict[str, Any]:
    """The HER baseline ``name`` (SB3's DQN / DDPG, sb3-contrib's TQC) with its helper's settings on ``env_id``,
    in rl-zoo3's words: the action noise as ``noise_type`` and ``noise_std``, the replay buffer class by name,
    its kwargs and the policy's as strings."""
    helper, normalize = her_helper(name, env_id)
    settings = helper(ENVIRONMENTS[env_id].max_episode_steps)
    noise = settings.pop("action_noise", None)
    if noise is not None:
        settings.update(noise_type="normal", noise_std=float(noise._sigma[0]))
    settings.update(
        replay_buffer_class=settings["replay_buffer_class"].__name__,
        replay_buffer_kwargs=python_text(settings["replay_buffer_kwargs"]),
        policy_kwargs=python_text(settings["policy_kwargs"]),
    )
    return {"policy": "MultiInputPolicy", **settings, **({"normalize": True} if normalize else {})}


def defaults(function: Any) -> dict[str, Any]:
    """The keyword arguments of ``function`` that have defaults, with them."""
    return {p.name: p.default for p in inspect.signature(function).parameters.values() if p.default is not p.empty}


def package_settings(name: str, env_id: str) -> dict[str, Any]:
    """The package's algorithm ``name`` at its constructor's defaults (``LISTED``) and the first table row's
    exceptions on ``env_id`` (``TableRow.algorithm_kwargs``), with its policy's network and, for GCSL-NF, its
    distance by registry name and neighbourhood, in rl-zoo3's words."""
    model_class = ALGORITHMS[name].model_class
    exceptions = first_row(env_id).algorithm_kwargs.get(name, {})
    if unlisted := (set(exceptions) - set(LISTED)) | (set(exceptions) & {"distance_class", "distance_kwargs"}):
        raise ValueError(f"the {env_id} row's exceptions {sorted(unlisted)} of {name} have no place in its zoo entry")
    found = {**defaults(model_class.__init__), **exceptions}
    settings: dict[str, Any] = {key: found[key] for key in LISTED if key in found}
    if "distance_class" in settings:
        distance = settings["distance_class"]
        settings["distance_class"] = next(key for key, cls in DISTANCES.items() if cls is distance)
        settings["distance_kwargs"] = {"threshold": defaults(distance.__init__)["threshold"]}
    policy = model_class.policy_aliases["MultiInputPolicy"].policy_class_for(action_space_of(env_id))  # type: ignore[attr-defined]
    network = {"net_arch": list(DEFAULT_NET_ARCH), "activation_fn": nn.SiLU}
    network.update({key: value for key, value in resolved_arguments(policy, {}).items() if key == "representation_dim"})
    return {"policy": "MultiInputPolicy", **settings, "policy_kwargs": python_text(network)}


def entry(name: str, env_id: str) -> dict[str, Any]:
    """The rl-zoo3 entry of algorithm ``name`` on ``env_id``."""
    settings = her_settings(name, env_id) if name in HER_SETTINGS else package_settings(name, env_id)
    env_kwargs = ALGORITHMS[name].env_kwargs
    return {"n_timesteps": first_row(env_id).steps, **({"env_kwargs": dict(env_kwargs)} if env_kwargs else {}), **settings,
            "monitor_kwargs": MONITOR}  # fmt: skip


def hyperparams(name: str) -> dict[str, dict[str, Any]]:
    """Every registered env the algorithm supports -> its entry."""
    return {env_id: entry(name, env_id) for env_id in ENVIRONMENTS if ALGORITHMS[name].supports(action_space_of(env_id))}


def file_text(name: str) -> str:
    """The file's text: a header that says how it is used and made, then one block per env id."""
    settings = hyperparams(name)
    header = (
        f"# rl-zoo3 settings of {ALGORITHMS[name].paper_name} for every env it supports, "
        f"{ORIGINS.get(name, PAPERS)}.\n"
        f"#   python -m sb3_gcslnf.zoo train --algo {name} --env {next(iter(settings))}\n"
        "# Generated by `python -m sb3_gcslnf.zoo.hyperparams`; tests/test_zoo_hyperparams.py checks it is current.\n\n"
    )
    entries = (
        yaml.safe_dump({env_id: copy.deepcopy(settings)}, sort_keys=False, width=127)
        for env_id, settings in hyperparams(name).items()
    )
    return header + "\n".join(entries)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("hyperparams"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in ALGORITHMS:
        (args.out / f"{name}.yml").write_text(file_text(name))
        print(f"wrote {args.out / f'{name}.yml'}")


if __name__ == "__main__":
    main()
