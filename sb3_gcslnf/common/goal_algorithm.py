"""Base class of the package's algorithms: off-policy, goal-conditioned, trained from whole episodes."""

from __future__ import annotations

import io
import pathlib
import warnings
from collections import defaultdict, deque
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.utils import safe_mean

from sb3_gcslnf.common.buffer_checks import check_replay_buffer
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.goal_env_checks import check_action_noise, check_goal_env
from sb3_gcslnf.common.goal_metrics import GoalMetrics
from sb3_gcslnf.common.hyperparameters import RULES, check_hyperparameters
from sb3_gcslnf.common.policies import ActionSpaceSelector, GoalConditionedPolicy

SelfGoalAlgorithm = TypeVar("SelfGoalAlgorithm", bound="GoalConditionedAlgorithm")


class GoalConditionedAlgorithm(OffPolicyAlgorithm):
    """Checks the goal env, picks the policy for its action space and keeps episodes in an ``EpisodeReplayBuffer``.

    Subclasses set ``policy_aliases = {"MultiInputPolicy": <their ActionSpaceSelector>}``, whose ``policies``
    also say which action spaces the algorithm supports, and implement ``_gradient_step``: ``train`` runs it
    ``gradient_steps`` times and logs the mean of each value it returns as ``train/<key>``.
    The parameters are SB3's ``OffPolicyAlgorithm``'s; each subclass documents those it takes.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {}
    #: finished episodes the buffer must hold before the first gradient step
    min_episodes_to_train: ClassVar[int] = 1
    #: the replay buffer by default, and the class every buffer given must derive from (it has the samplers used)
    buffer_class: ClassVar[type[EpisodeReplayBuffer]] = EpisodeReplayBuffer

    policy: GoalConditionedPolicy
    replay_buffer: EpisodeReplayBuffer
    observation_space: spaces.Dict  # check_goal_env checks it

    def __init__(
        self,
        policy: str | type[BasePolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule,
        buffer_size: int,
        learning_starts: int,
        batch_size: int,
        gamma: float,
        train_freq: int | tuple[int, str],
        gradient_steps: int,
        replay_buffer_class: type[EpisodeReplayBuffer] | None,
        replay_buffer_kwargs: dict[str, Any] | None,
        policy_kwargs: dict[str, Any] | None,
        stats_window_size: int,
        tensorboard_log: str | None,
        verbose: int,
        device: th.device | str,
        seed: int | None,
        action_noise: Any = None,
        tau: float = 1.0,
    ):
        replay_buffer_class = check_replay_buffer(replay_buffer_class, self.buffer_class, replay_buffer_kwargs)
        super().__init__(
            policy,
            env,  # type: ignore[arg-type]  # SB3 annotates GymEnv | str here, but its load() passes None (BaseAlgorithm takes it)
            learning_rate,
            buffer_size=buffer_size,
            learning_starts=learning_starts,
            batch_size=batch_size,
            tau=tau,
            gamma=gamma,
            train_freq=train_freq,
            gradient_steps=gradient_steps,
            action_noise=action_noise,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            support_multi_env=True,
            seed=seed,
            sde_support=False,
        )
        self._warned_no_update = False
        self.last_train_means: dict[str, float] = {}  # the logged means of the latest ``train`` call
        if self.env is not None:
            check_goal_env(self.env, self.supported_action_spaces(), type(self).__name__, self.reads_env_reward())
            check_action_noise(self.action_noise, self.action_space)
            self._check_buffer_holds_enough_episodes()

    def _check_buffer_holds_enough_episodes(self) -> None:
        """Refuse a buffer that cannot hold the finished episodes training needs while the next one is written."""
        assert self.env is not None
        spec = self.env.get_attr("spec", indices=[0])[0]
        horizon = getattr(spec, "max_episode_steps", None)
        per_column = self.buffer_size // self.env.num_envs
        needed = (self.min_episodes_to_train + 1) * horizon if horizon else 0
        if per_column < needed:
            raise ValueError(
                f"buffer_size {self.buffer_size} ({per_column} transitions per env column) cannot train "
                f"{type(self).__name__}: it needs {self.min_episodes_to_train} finished episode(s) of up to {horizon} "
                f"steps while the next one is written, so at least {needed} per column "
                f"(buffer_size >= {needed * self.env.num_envs})"
            )

    def reads_env_reward(self) -> bool:
        """Whether training asks the env's ``compute_reward``, which the env is then checked for: GCSL-NF, GCSL and
        ContrastiveRL learn from the goals alone (the TD baselines say yes)."""
        return False

    @classmethod
    def supported_action_spaces(cls) -> tuple[type[spaces.Space], ...]:
        """The action space types this algorithm has a policy for."""
        selector = cls.policy_aliases["MultiInputPolicy"]
        assert issubclass(selector, ActionSpaceSelector)
        return tuple(selector.policies)

    def _get_policy_from_name(self, policy_name: str) -> type[BasePolicy]:
        if policy_name not in self.policy_aliases:
            raise ValueError(
                f"{type(self).__name__} takes 'MultiInputPolicy' (goal envs have Dict observations) "
                f"or a policy class; got {policy_name!r}"
            )
        return self.policy_aliases[policy_name]

    def set_env(self, env: GymEnv, force_reset: bool = True) -> None:
        """SB3's ``set_env``; the new env is checked as the constructor checks its env (a goal env with a ``Dict``
        observation and an action space this algorithm supports)."""
        env = self._wrap_env(env, self.verbose)
        check_goal_env(env, self.supported_action_spaces(), type(self).__name__, self.reads_env_reward())
        super().set_env(env, force_reset)

    def _setup_learn(self, total_timesteps, callback=None, reset_num_timesteps=True, tb_log_name="run", progress_bar=False):
        if self.replay_buffer is not None and (reset_num_timesteps or self._last_obs is None):
            # The env is about to be reset: the episodes it was running will never finish.
            self._discard_unfinished_episodes("learn() resets the env")
        if reset_num_timesteps or not hasattr(self, "ep_distance_buffers"):
            self.ep_distance_buffers: dict[str, deque[float]] = {}  # info key -> the latest episodes' final values
        return super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)

    @classmethod
    def load(cls, path, env=None, device="auto", custom_objects=None, print_system_info=False, force_reset=True, **kwargs):
        """SB3's ``load``; the restored arguments are checked by the rules the constructor checks them by (but those
        the caller replaces: rl-zoo3 loads with ``custom_objects={"learning_rate": 0.0, ...}`` to act only)."""
        model = super().load(path, env, device, custom_objects, print_system_info, force_reset, **kwargs)
        replaced = {*(custom_objects or {}), *kwargs}
        restored = {name: getattr(model, name) for name in RULES if hasattr(model, name) and name not in replaced}
        check_hyperparameters(f"{cls.__name__} loaded from {path}", restored)
        return model

    def load_replay_buffer(self, path: str | pathlib.Path | io.BufferedIOBase, truncate_last_traj: bool = True) -> None:
        """SB3's ``load_replay_buffer``. The episodes that were running when the buffer was saved are dropped
        (with a warning): their ends were never stored, and the env has moved on. The episode the env runs now
        is stored from its next step on, as an episode of its own. A file of another buffer, or of other observation
        or action shapes (another env's), is refused; the model keeps the buffer it had."""
        previous = self.replay_buffer
        super().load_replay_buffer(path, truncate_last_traj)
        if not isinstance(self.replay_buffer, self.buffer_class):
            loaded, self.replay_buffer = self.replay_buffer, previous
            raise ValueError(f"{type(self).__name__} needs a {self.buffer_class.__name__}, the file holds a {type(loaded)}")
        held, expected = ({**{key: space.shape for key, space in getattr(obs, "spaces", {}).items()},
                           "actions": act.shape or act}  # a Discrete space has no shape: itself, Discrete(n)
                          for obs, act in [(self.replay_buffer.observation_space, self.replay_buffer.action_space),
                                           (self.observation_space, self.action_space)])  # fmt: skip
        if held != expected:
            self.replay_buffer = previous
            raise ValueError(f"the replay buffer in {path} holds {held}; this {type(self).__name__} takes {expected}")
        self._discard_unfinished_episodes("the loaded buffer's running episodes never finished")

    def _discard_unfinished_episodes(self, reason: str) -> None:
        running = self.replay_buffer.n_unfinished_episodes
        dropped = self.replay_buffer.discard_unfinished_episodes()
        if dropped:
            warnings.warn(
                f"{reason}: dropped {running} unfinished episode(s), {dropped} transition(s); "
                "only finished episodes are sampled",
                stacklevel=3,
            )

    def learn(
        self: SelfGoalAlgorithm,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfGoalAlgorithm:
        """SB3's ``learn``: collect ``total_timesteps`` env steps, training every ``train_freq`` steps once the buffer
        holds enough finished episodes. The TensorBoard run is named after the algorithm unless ``tb_log_name`` is given.

        :param total_timesteps: env steps to collect (summed over the env columns).
        :param callback: SB3 callback(s) called at every step.
        :param log_interval: episodes between two logger dumps.
        :param tb_log_name: the TensorBoard run's name (None: the class's name).
        :param reset_num_timesteps: start the step count (and the env) anew; False continues a run, as after
            ``load_latest_checkpoint``.
        :param progress_bar: show a progress bar (tqdm and rich).
        :return: the model itself.
        """
        tb_log_name = tb_log_name or type(self).__name__
        return super().learn(total_timesteps, callback, log_interval, tb_log_name, reset_num_timesteps, progress_bar)

    def _update_info_buffer(self, infos: list[dict[str, Any]], dones: np.ndarray | None = None) -> None:
        """SB3's episode statistics, and the paper's metric: each finished episode's final distance(s) and success
        from ``GoalMetrics`` (the env's ``*distance`` infos, else ``||achieved_goal - desired_goal||``; its
        ``is_success``, else ``success`` or a sparse ``compute_reward``, into SB3's ``rollout/success_rate``)."""
        super()._update_info_buffer(infos, dones)
        if dones is None:
            return
        for column in np.flatnonzero(dones):
            for key, value in self._goal_metrics().final(infos[column], int(column)).items():
                if key != "is_success":
                    buffer = self.ep_distance_buffers.setdefault(key, deque(maxlen=self._stats_window_size))
                    buffer.append(value)
                elif infos[column].get("is_success") is None:  # SB3 keeps the env's own is_success itself
                    assert self.ep_success_buffer is not None
                    self.ep_success_buffer.append(value)

    def _goal_metrics(self) -> GoalMetrics:
        """The metric source of the current env (undoing its ``VecNormalize`` on the final observations)."""
        metrics = getattr(self, "_metrics_source", None)
        if metrics is None or metrics.env is not self.env:
            assert self.env is not None
            metrics = self._metrics_source = GoalMetrics(self.env, normalized_by=self.get_vec_normalize_env())
        return metrics

    def dump_logs(self) -> None:
        """SB3's logs (with ``rollout/success_rate``), and ``rollout/final_<key>``: the mean final ``distance`` (and
        every ``*_distance``) of the latest ``stats_window_size`` episodes, the paper's metric."""
        for key, values in getattr(self, "ep_distance_buffers", {}).items():
            self.logger.record(f"rollout/final_{key}", safe_mean(values))
        super().dump_logs()

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "ep_distance_buffers", "_metrics_source"]

    def _optimizers(self) -> list[th.optim.Optimizer]:
        """Every optimizer of the model (their learning rates follow the schedule)."""
        return self.policy.optimizers

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy"] + [f"policy.{name}" for name in self.policy.optimizer_names], []

    def _ready_to_train(self) -> bool:
        return self.replay_buffer.n_finished_episodes >= self.min_episodes_to_train

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        """``gradient_steps`` updates of every network, each from ``batch_size`` sampled rows, once the buffer holds
        ``min_episodes_to_train`` finished episodes (before that, none; a warning where the buffer is too small to
        ever hold them). The mean of each value an update returns is logged as ``train/<key>`` and kept in
        ``last_train_means``."""
        if not self._ready_to_train():
            self._warn_if_buffer_too_small()
            return
        self.policy.set_training_mode(True)
        self._update_learning_rate(self._optimizers())
        logs: dict[str, list[float]] = defaultdict(list)
        for _ in range(gradient_steps):
            for key, value in self._gradient_step(batch_size).items():
                logs[key].append(value)
            self._n_updates += 1
        self._record_means(logs)

    def _warn_if_buffer_too_small(self) -> None:
        """Warn once when enough episodes have finished but too few stay in the buffer to train on."""
        buffer = self.replay_buffer
        if self._warned_no_update or buffer.n_closed_episodes < self.min_episodes_to_train:
            return
        self._warned_no_update = True
        warnings.warn(
            f"{type(self).__name__} cannot train: {buffer.n_closed_episodes} episodes have finished but the buffer "
            f"keeps {buffer.n_finished_episodes} of the {self.min_episodes_to_train} needed; buffer_size "
            f"{self.buffer_size} is too small for these episodes: raise it",
            stacklevel=2,
        )

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        """One update of every network from ``batch_size`` sampled rows; returns the values to log."""
        raise NotImplementedError

    def _record_means(self, values: dict[str, list[float]]) -> None:
        """Log the mean of each value of this ``train`` call, and keep them in ``last_train_means``."""
        self.last_train_means = {key: float(np.mean(series)) for key, series in values.items()}
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        for key, mean in self.last_train_means.items():
            self.logger.record(f"train/{key}", mean)
