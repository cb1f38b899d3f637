"""SB3's DQN, DDPG and sb3-contrib's TQC as the HER baselines build them: ``predict`` refuses an observation of
other keys or shapes, or with NaN or inf, naming the key, and ``learn`` a budget that is not an integer >= 1 (SB3
returns arbitrary actions for a NaN goal, and trains on ``learn(-5)`` or ``learn(2.5)`` without a word).

Each class is named as SB3's, derives from it and adds nothing else: it trains, saves and logs as SB3's does, a run
identity reads the same class name, and SB3's own ``DQN.load`` (...) loads what it saves, without this package.
``build_her_model`` builds them: it copies the caller's dict arguments and checks every argument first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import gymnasium as gym
import sb3_contrib
import stable_baselines3
from gymnasium import spaces
from stable_baselines3 import SAC
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.type_aliases import GymEnv
from stable_baselines3.common.vec_env import VecCheckNan, VecEnv, VecNormalize

from sb3_gcslnf.common.hyperparameters import ENTROPY_TUNED_RULES, RULES, check_hyperparameters
from sb3_gcslnf.common.policies import check_finite, check_observation

Model = TypeVar("Model", bound=BaseAlgorithm)


class CheckedInputs(BaseAlgorithm):
    """Checks what ``predict`` and ``learn`` are given before SB3 acts on it (a mixin before SB3's class)."""

    def predict(self, observation, state=None, episode_start=None, deterministic=False):
        if isinstance(self.observation_space, spaces.Dict):
            check_observation(observation, self.observation_space)
        else:
            check_finite({"observation": observation})
        return super().predict(observation, state, episode_start, deterministic)

    def learn(self, total_timesteps, *args, **kwargs):
        check_hyperparameters(f"{type(self).__name__}.learn", {"total_timesteps": total_timesteps})
        return super().learn(total_timesteps, *args, **kwargs)


class DQN(CheckedInputs, stable_baselines3.DQN):
    """SB3's DQN, its inputs checked (``CheckedInputs``)."""


class DDPG(CheckedInputs, stable_baselines3.DDPG):
    """SB3's DDPG, its inputs checked (``CheckedInputs``)."""


class TQC(CheckedInputs, sb3_contrib.TQC):
    """sb3-contrib's TQC, its inputs checked (``CheckedInputs``)."""


def copied(value: Any) -> Any:
    """``value`` with every dict and list in it copied (SB3 adds keys to ``policy_kwargs``); the rest is shared."""
    if isinstance(value, dict):
        return {key: copied(item) for key, item in value.items()}
    return [copied(item) for item in value] if isinstance(value, list) else value


def episode_length_of(env: gym.Env | VecEnv, episode_length: int | None) -> int:
    """``episode_length`` if given, else the env's ``spec.max_episode_steps``."""
    if episode_length is not None:
        return episode_length
    spec = env.get_attr("spec", indices=[0])[0] if isinstance(env, VecEnv) else env.spec
    if spec is None or spec.max_episode_steps is None:
        raise ValueError("the HER baselines need the episode length: pass episode_length or an env with a TimeLimit spec")
    return int(spec.max_episode_steps)


def check_her_arguments(owner: str, model_class: type[BaseAlgorithm], arguments: dict[str, Any]) -> None:
    """``check_hyperparameters`` of SB3's arguments (SAC's and TQC's ``ent_coef`` may be "auto"), and of the hidden
    layer sizes in ``policy_kwargs`` (a list, or SB3's dict of lists for the actor and the critic)."""
    tuned = issubclass(model_class, (SAC, sb3_contrib.TQC))
    check_hyperparameters(owner, arguments, rules=ENTROPY_TUNED_RULES if tuned else RULES)
    policy_kwargs = arguments.get("policy_kwargs") or {}
    if not isinstance(policy_kwargs, dict):
        raise ValueError(f"{owner}: policy_kwargs must be a dict or None, got {policy_kwargs!r}")
    net_arch = policy_kwargs.get("net_arch")
    for sizes in net_arch.values() if isinstance(net_arch, dict) else [net_arch]:
        check_hyperparameters(f"{owner} policy_kwargs", {"net_arch": sizes})


def build_her_model(
    model_class: type[Model],
    settings: Callable[[int], dict[str, Any]],
    env: GymEnv | str,
    episode_length: int | None,
    overrides: dict[str, Any],
    normalize: bool = False,
) -> Model:
    """``model_class("MultiInputPolicy", env)`` with ``settings(T)``, any of them replaced by a copy of ``overrides``,
    after checking them (``check_her_arguments``); the env refuses NaN or inf observations (SB3's ``VecCheckNan``), as
    the package's own algorithms do.

    :param model_class: SB3's (or sb3-contrib's) off-policy class, or its subclass here.
    :param settings: T -> the class's keyword arguments.
    :param env: the goal env, or its id.
    :param episode_length: T; None reads the env's spec.
    :param overrides: keyword arguments replacing those of ``settings``.
    :param normalize: observations and rewards through SB3's ``VecNormalize``, as rl-zoo3's ``normalize: True``
        does (its ``gamma`` the model's); the model's ``get_vec_normalize_env()`` returns it.
    """
    env = gym.make(env) if isinstance(env, str) else env
    arguments = {**settings(episode_length_of(env, episode_length)), **copied(overrides)}
    check_her_arguments(model_class.__name__, model_class, arguments)
    checked_env: VecEnv = VecCheckNan(BaseAlgorithm._wrap_env(env, arguments.get("verbose", 0)), raise_exception=True)
    if normalize:
        checked_env = VecNormalize(checked_env, gamma=arguments.get("gamma", 0.99))
    return model_class("MultiInputPolicy", checked_env, **arguments)
