"""The paper's learned distance p_phi (eq. 6-9) as the reward of SB3's HER: ``LearnedRewardHerReplayBuffer``.

SB3's ``HerReplayBuffer`` asks the env's ``compute_reward(achieved, desired, info)`` for the reward of every
relabelled transition, and keeps the env's reward for the others. This buffer asks p_phi instead, for both:
r = reward(p_phi(next achieved goal, desired goal)), so the env needs no reward function at all. p_phi trains
online, one gradient step of eq. 9 per ``sample`` call (one per gradient step of DQN, DDPG, SAC or TQC), on
the pairs GCSL-NF draws (eq. 6-8) from the buffer's finished episodes, with GCSL-NF's network and rate.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F
from gymnasium import spaces
from stable_baselines3 import HerReplayBuffer
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.type_aliases import DictReplayBufferSamples
from stable_baselines3.common.utils import ConstantSchedule
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from sb3_gcslnf.common.episode_buffer import distance_pairs, normalised
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.samples import DistancePairs
from sb3_gcslnf.common.torch_layers import minimise
from sb3_gcslnf.distances.learned import LearnedDistance


def proximity_minus_one(logits: th.Tensor) -> th.Tensor:
    """r = p - 1, in [-1, 0]: 0 at the goal, -1 far from it, as SB3's sparse reward but graded."""
    return th.sigmoid(logits) - 1.0


def log_proximity(logits: th.Tensor) -> th.Tensor:
    """r = log p, in (-inf, 0]: far pairs are told apart by how far."""
    return F.logsigmoid(logits)


def proximity_threshold(logits: th.Tensor) -> th.Tensor:
    """r = -1 where p < 1/2, else 0: SB3's sparse reward with p_phi's own decision boundary."""
    return -(logits < 0).float()


DEFAULT_REWARD_FORM = "log_proximity"  # far pairs stay apart; under p - 1 they all sit near -1 (measured: the docs)
REWARD_FORMS: dict[str, Callable[[th.Tensor], th.Tensor]] = {
    "proximity_minus_one": proximity_minus_one,
    "log_proximity": log_proximity,
    "threshold": proximity_threshold,
}

#: SB3's DQN, DDPG, SAC and TQC -> their subclasses that save p_phi (``learned_reward_models`` defines and enters them)
SAVING_P_PHI: dict[type[BaseAlgorithm], type[BaseAlgorithm]] = {}


class UnsavedPPhi:
    """Kept by a model whose class does not save p_phi (SB3's own DQN, ...) with this buffer: SB3's ``save`` pickles
    the model's attributes, and pickling this one warns that the file will not hold p_phi.

    :param model_class: the model's class name.
    :param saving_class: the package's class that saves p_phi, to use instead.
    """

    def __init__(self, model_class: str, saving_class: str) -> None:
        self.model_class, self.saving_class = model_class, saving_class

    def __reduce__(self) -> tuple[type[UnsavedPPhi], tuple[str, str]]:
        warnings.warn(
            f"{self.model_class}.save does not save p_phi, the learned reward of its LearnedRewardHerReplayBuffer: a "
            f"reloaded model starts from a fresh p_phi. Build the model as sb3_gcslnf.her.{self.saving_class}, "
            "which saves it",
            UserWarning,
            stacklevel=2,
        )
        return UnsavedPPhi, (self.model_class, self.saving_class)

    def __deepcopy__(self, memo: dict[int, Any]) -> UnsavedPPhi:
        return self  # copying a model keeps p_phi: no warning


def mark_if_p_phi_is_not_saved(buffer: HerReplayBuffer) -> None:
    """Give the algorithm building ``buffer`` (SB3 passes the buffer no reference to it: the ``self`` of the calling
    ``_setup_model``) an ``UnsavedPPhi`` unless its class saves p_phi (``SAVING_P_PHI``)."""
    frame, owner = inspect.currentframe(), None
    for _ in range(8):  # this function, the buffer's __init__ (and its subclasses'), then the algorithm's
        frame = frame.f_back if frame is not None else None
        candidate = frame.f_locals.get("self") if frame is not None else None
        if isinstance(candidate, OffPolicyAlgorithm) and candidate.replay_buffer_class is type(buffer):
            owner = candidate
            break
    del frame  # no reference cycle through this frame
    if owner is None or isinstance(owner, tuple(SAVING_P_PHI.values())):
        return
    base = next((cls for cls in type(owner).__mro__ if cls in SAVING_P_PHI), None)
    saving = SAVING_P_PHI[base].__name__ if base is not None else " / ".join(c.__name__ for c in SAVING_P_PHI.values())
    owner._unsaved_p_phi = UnsavedPPhi(type(owner).__name__, saving)  # type: ignore[attr-defined]


class LearnedRewardHerReplayBuffer(HerReplayBuffer):
    """SB3's ``HerReplayBuffer`` whose rewards, original and relabelled, come from p_phi trained online.

    Use it as ``replay_buffer_class`` of DQN, DDPG, SAC or TQC; the package's ``LearnedRewardDQN`` (``...DDPG``,
    ``...SAC``, ``...TQC``) save p_phi with the model and log its loss (SB3's own classes warn when saved).

    :param reward_form: how the proximity p becomes a reward: ``"log_proximity"`` (log p, the default: the form
        that learned best, ``reproduction/benchmarks/learned_reward.py``), ``"proximity_minus_one"`` (p - 1) or
        ``"threshold"`` (-1 where p < 1/2, else 0); ``REWARD_FORMS``.
    :param distance_kwargs: keyword arguments of ``LearnedDistance`` (threshold n = 5, ``net_arch``,
        ``pairs_per_step``, ...).
    :param distance_learning_rate: Adam's rate for p_phi (GCSL-NF's 1e-3).

    The other arguments are SB3's ``HerReplayBuffer``'s (the algorithm passes the buffer's size, spaces, device,
    ``n_envs`` and ``env``).
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        env: VecEnv,
        device: th.device | str = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
        n_sampled_goal: int = 4,
        goal_selection_strategy: str = "future",
        copy_info_dict: bool = False,
        reward_form: str = DEFAULT_REWARD_FORM,
        distance_kwargs: dict[str, Any] | None = None,
        distance_learning_rate: float = 1e-3,
    ):
        if reward_form not in REWARD_FORMS:
            raise ValueError(f"reward_form must be one of {', '.join(REWARD_FORMS)}, got {reward_form!r}")
        check_hyperparameters(type(self).__name__, {"distance_kwargs": distance_kwargs})
        super().__init__(
            buffer_size, observation_space, action_space, env, device, n_envs, optimize_memory_usage,
            handle_timeout_termination, n_sampled_goal, goal_selection_strategy, copy_info_dict,
        )  # fmt: skip
        self.reward_form = reward_form
        goal_dim = spaces.flatdim(observation_space["desired_goal"])
        self.distance = LearnedDistance(goal_dim, ConstantSchedule(distance_learning_rate), **(distance_kwargs or {}))
        self.distance.to(self.device)
        self.distance_loss: float | None = None  # of the last gradient step, for the algorithm's logger
        mark_if_p_phi_is_not_saved(self)

    # ------------------------------------------------------------------ rewards
    def learned_rewards(self, next_achieved: np.ndarray, desired: np.ndarray, env: VecNormalize | None) -> th.Tensor:
        """reward(p_phi(achieved goal of s_t+1, g)) of each row, shape (batch, 1), without gradient."""
        goals = [self.to_torch(normalised(g, "desired_goal", env)) for g in (next_achieved, desired)]
        with th.no_grad():
            logits = self.distance.logits(goals[0].flatten(1), goals[1].flatten(1))
        return REWARD_FORMS[self.reward_form](logits).reshape(-1, 1)

    def _get_real_samples(
        self, batch_indices: np.ndarray, env_indices: np.ndarray, env: VecNormalize | None = None
    ) -> DictReplayBufferSamples:
        """SB3's transitions with their own goal, the env's reward replaced by p_phi's."""
        samples = super()._get_real_samples(batch_indices, env_indices, env)
        next_achieved = self.next_observations["achieved_goal"][batch_indices, env_indices]
        desired = self.observations["desired_goal"][batch_indices, env_indices]
        return samples._replace(rewards=self.learned_rewards(next_achieved, desired, env))

    def _get_virtual_samples(
        self, batch_indices: np.ndarray, env_indices: np.ndarray, env: VecNormalize | None = None
    ) -> DictReplayBufferSamples:
        """SB3's relabelled transitions (a goal from ``_sample_goals``), rewarded by p_phi: no ``compute_reward``."""
        observations = {key: array[batch_indices, env_indices] for key, array in self.observations.items()}
        next_observations = {key: array[batch_indices, env_indices] for key, array in self.next_observations.items()}
        goals = self._sample_goals(batch_indices, env_indices)
        observations["desired_goal"] = next_observations["desired_goal"] = goals
        terminated = self.dones[batch_indices, env_indices] * (1 - self.timeouts[batch_indices, env_indices])

        def tensors(batch: dict[str, np.ndarray]) -> dict[str, th.Tensor]:
            return {key: self.to_torch(array) for key, array in self._normalize_obs(batch, env).items()}  # type: ignore[union-attr]

        return DictReplayBufferSamples(
            observations=tensors(observations),
            actions=self.to_torch(self.actions[batch_indices, env_indices]),
            next_observations=tensors(next_observations),
            dones=self.to_torch(terminated).reshape(-1, 1),
            rewards=self.learned_rewards(next_observations["achieved_goal"], goals, env),
        )

    def sample(self, batch_size: int, env: VecNormalize | None = None) -> DictReplayBufferSamples:  # type: ignore[override]
        """SB3's HER batch rewarded by p_phi as it stands; then p_phi's gradient step (eq. 9) on its own pairs."""
        samples = super().sample(batch_size, env)
        self.train_distance(self.distance.pairs_per_step or batch_size, env)
        return samples

    # ------------------------------------------------------------------ p_phi
    def train_distance(self, n_pairs: int, env: VecNormalize | None = None) -> None:
        """One gradient step of eq. 9 on ``n_pairs`` pairs (a third of each kind); none before two finished episodes."""
        firsts = self._episode_firsts()
        if len(firsts) < 2:
            return
        loss = self.distance.loss(self._distance_pairs(max(n_pairs // 3, 1), self.distance.threshold, firsts, env))
        minimise(loss, [self.distance.optimizer])
        self.distance_loss = loss.item()

    def _filled(self) -> int:
        """Positions written so far: the rest of the arrays holds no episode."""
        return self.buffer_size if self.full else self.pos

    def _episode_firsts(self) -> np.ndarray:
        """Flat indices (position * n_envs + env) of the first transition of every finished episode, ascending."""
        filled = self._filled()
        positions = np.arange(filled)[:, None]
        return np.flatnonzero((self.ep_length[:filled] > 0) & (self.ep_start[:filled] % self.buffer_size == positions))

    def sample_distance_pairs(self, batch_size: int, threshold: int, env: VecNormalize | None = None) -> DistancePairs:
        """GCSL-NF's pairs for eq. 6-8 (the episode buffer's sampler) from finished episodes only: anchors uniform
        over the states of the episodes of uniformly drawn finished transitions."""
        return self._distance_pairs(batch_size, threshold, self._episode_firsts(), env)

    def _distance_pairs(self, batch_size: int, threshold: int, firsts: np.ndarray, env: VecNormalize | None) -> DistancePairs:
        finished = np.flatnonzero(self.ep_length[: self._filled()] > 0)
        position, column = np.divmod(finished[np.random.randint(len(finished), size=batch_size)], self.n_envs)
        start, length = self.ep_start[position, column], self.ep_length[position, column]
        return distance_pairs(self, start, length, column, firsts, self.ep_length, threshold, env)
