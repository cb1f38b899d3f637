"""Optuna search spaces for rl-zoo3's ``-optimize``, one per algorithm of the package.

rl-zoo3 calls ``SAMPLERS[algo](trial, n_actions, n_envs, additional_args)`` for a trial's hyperparameters
and ``CONVERTERS[algo](trial.params)`` to rebuild them for ``--trial-id``; both go through one conversion
per algorithm, so the two cannot disagree. The HER baselines use rl-zoo3's own DQN / TD3 / TQC / SAC spaces.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import optuna
from rl_zoo3.hyperparams_opt import (
    convert_offpolicy_params,
    sample_dqn_params,
    sample_sac_params,
    sample_td3_params,
    sample_tqc_params,
)
from torch import nn

from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH

NET_ARCHS = {"small": [64, 64], "medium": [256, 256], "paper": list(DEFAULT_NET_ARCH), "big": [512, 512]}
Params = dict[str, Any]


def _suggest_common(trial: optuna.Trial) -> Params:
    """Adam's learning rate, the batch size and the networks' size: what every algorithm here has."""
    return {
        "learning_rate": trial.suggest_float("learning_rate", 1e-4, 3e-3, log=True),
        "batch_size_pow": trial.suggest_int("batch_size_pow", 6, 9),  # 64 .. 512
        "net_arch": trial.suggest_categorical("net_arch", list(NET_ARCHS)),
    }


def _convert_common(params: Params) -> Params:
    return {
        "learning_rate": params["learning_rate"],
        "batch_size": 2 ** params["batch_size_pow"],
        "policy_kwargs": {"net_arch": NET_ARCHS[params["net_arch"]], "activation_fn": nn.SiLU},
    }


def _suggest_gamma(trial: optuna.Trial, low: float, high: float) -> float:
    return trial.suggest_float("one_minus_gamma", low, high, log=True)


def suggest_gcslnf(trial: optuna.Trial) -> Params:
    return {
        **_suggest_common(trial),
        "one_minus_gamma": _suggest_gamma(trial, 0.005, 0.1),  # the L_o weight gamma^(T - t)
        "alpha": trial.suggest_float("alpha", 0.02, 1.0, log=True),
        "beta_original": trial.suggest_float("beta_original", 0.25, 4.0, log=True),
        "threshold": trial.suggest_int("threshold", 2, 15),
    }


def convert_gcslnf(params: Params) -> Params:
    return {
        **_convert_common(params),
        "gamma": 1 - params["one_minus_gamma"],
        "alpha": params["alpha"],
        "beta_original": params["beta_original"],
        "distance_kwargs": {"threshold": params["threshold"], "net_arch": NET_ARCHS[params["net_arch"]]},
    }


def suggest_gcsl(trial: optuna.Trial) -> Params:
    return {**_suggest_common(trial), "random_episodes": trial.suggest_categorical("random_episodes", [0, 20, 50, 200])}


def convert_gcsl(params: Params) -> Params:
    return {**_convert_common(params), "random_episodes": params["random_episodes"]}


def suggest_wgcsl(trial: optuna.Trial) -> Params:
    return {
        **suggest_gcsl(trial),
        "one_minus_gamma": _suggest_gamma(trial, 0.001, 0.05),
        "max_percentile": trial.suggest_float("max_percentile", 0.0, 90.0),
        "clip_max": trial.suggest_float("clip_max", 2.0, 50.0, log=True),
        "tau": trial.suggest_float("tau", 0.005, 0.2, log=True),
    }


def convert_wgcsl(params: Params) -> Params:
    names = ("max_percentile", "clip_max", "tau")
    return {**convert_gcsl(params), "gamma": 1 - params["one_minus_gamma"], **{name: params[name] for name in names}}


def suggest_her_a2c(trial: optuna.Trial) -> Params:
    return {
        **_suggest_common(trial),
        "one_minus_gamma": _suggest_gamma(trial, 0.001, 0.05),
        "relabel_fraction": trial.suggest_float("relabel_fraction", 0.5, 1.0),
        "tau": trial.suggest_float("tau", 0.005, 0.2, log=True),
        "ent_coef": trial.suggest_float("ent_coef", 1e-4, 0.1, log=True),
    }


def convert_her_a2c(params: Params) -> Params:
    names = ("relabel_fraction", "tau", "ent_coef")
    return {**_convert_common(params), "gamma": 1 - params["one_minus_gamma"], **{name: params[name] for name in names}}


def suggest_crl(trial: optuna.Trial) -> Params:
    return {**_suggest_common(trial), "representation_dim": trial.suggest_categorical("representation_dim", [16, 32, 64, 128])}


def convert_crl(params: Params) -> Params:
    converted = _convert_common(params)
    converted["policy_kwargs"]["representation_dim"] = params["representation_dim"]
    return converted


def _sampler(suggest: Callable[[optuna.Trial], Params], convert: Callable[[Params], Params]):
    """rl-zoo3's sampler signature around one search space."""

    def sample(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> Params:
        return convert(suggest(trial))

    return sample


SPACES = {
    "gcslnf": (suggest_gcslnf, convert_gcslnf),
    "gcsl": (suggest_gcsl, convert_gcsl),
    "wgcsl": (suggest_wgcsl, convert_wgcsl),
    "her_a2c": (suggest_her_a2c, convert_her_a2c),
    "crl": (suggest_crl, convert_crl),
}
HER_PARAMS = ("n_sampled_goal", "goal_selection_strategy")  # what rl-zoo3's sample_her_params suggests


def convert_her_params(params: Params) -> Params:
    """rl-zoo3's off-policy converter, plus the HER replay settings its converter leaves as top-level keys
    (which DQN / DDPG would refuse); without action noise, the noise keys go (rl-zoo3 builds the noise from
    ``noise_type``/``noise_std`` only when there is one)."""
    params = dict(params)
    replay = {name: params.pop(name) for name in HER_PARAMS if name in params}
    if "noise_type" in params and params["noise_type"] is None:
        del params["noise_type"], params["noise_std"]
    converted = convert_offpolicy_params(params)
    if replay:
        converted["replay_buffer_kwargs"] = replay
    return converted


# the HER baselines: SB3's classes (and sb3-contrib's TQC) with rl-zoo3's own search space of their class; the zoo's
# SAC + HER columns (suite.ZOO_ALGORITHMS) with rl-zoo3's SAC space
HER_SAMPLERS = {"her_dqn": sample_dqn_params, "her_ddpg": sample_td3_params, "her_dqn_tuned": sample_dqn_params,
                "her_tqc": sample_tqc_params, "her_dqn_learned": sample_dqn_params,
                "her_ddpg_learned": sample_td3_params, "her_sac": sample_sac_params,
                "her_sac_learned": sample_sac_params}  # fmt: skip
SAMPLERS = {**{name: _sampler(*space) for name, space in SPACES.items()}, **HER_SAMPLERS}
CONVERTERS = {**{name: convert for name, (_, convert) in SPACES.items()}, **dict.fromkeys(HER_SAMPLERS, convert_her_params)}
# a registered algorithm without a search space of its own: what every algorithm here has (rate, batch, network)
COMMON_SPACE = (_suggest_common, _convert_common)


def sampler_and_converter(name: str) -> tuple[Callable, Callable]:
    """The Optuna sampler and converter of algorithm ``name``: its own, else ``COMMON_SPACE``."""
    if name in SAMPLERS:
        return SAMPLERS[name], CONVERTERS[name]
    return _sampler(*COMMON_SPACE), COMMON_SPACE[1]
