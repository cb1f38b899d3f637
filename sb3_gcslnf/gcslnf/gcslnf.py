"""GCSL-NF: goal-conditioned supervised learning with negative feedback (paper section 3, 5.4.1)."""

from __future__ import annotations

import inspect
from typing import Any, ClassVar, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from torch import nn

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.normalization import unbounded
from sb3_gcslnf.distances import GoalDistance, LearnedDistance, distance_class_of
from sb3_gcslnf.gcslnf.losses import feedback_loss, loss_original, loss_plus
from sb3_gcslnf.gcslnf.policies import GCSLNFPolicy, MultiInputPolicy


class GCSLNF(GoalConditionedAlgorithm):
    """GCSL-NF for Discrete (logistic Q heads) and Box (logistic critic + deterministic actor) actions.

    It collects greedily from the first step (exploration comes from the negative feedback) and, per
    gradient step, imitates hindsight tuples (L+, eq. 2 / 10), pulls Q(a_t | s_t, g) for the original
    goal towards p(s_T, g) (L_o, eq. 4), combines them as beta_plus * L+ + beta_original * L_o (eq. 5)
    and trains the distance function p (eq. 9); with Box actions the actor then ascends Q (eq. 11).
    No reward is used.

    :param policy: ``"MultiInputPolicy"`` or a policy class (``DiscreteGCSLNFPolicy``, ``ContinuousGCSLNFPolicy``).
    :param env: a goal env (Dict observation with ``observation``, ``achieved_goal``, ``desired_goal``), its
        id, or None (only for ``load``).
    :param learning_rate: Adam learning rate of every network (1e-3, appendix B), or a schedule.
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param learning_starts: steps collected before training; 0: greedy from the start, training begins
        once the buffer holds two finished episodes.
    :param batch_size: rows per network and gradient step: the policy sees ``original_batch_fraction`` of them as
        original-goal tuples and the rest as hindsight tuples (at least one of each), the distance ``batch_size``
        pairs (a third of each kind) unless its ``pairs_per_step`` says otherwise.
    :param original_batch_fraction: share of the policy's rows with the original goal (0.5; the paper gives no split).
    :param future_discount: how a hindsight goal's offset i - t is drawn from eq. 1's {1..T-t}, which the paper
        does not weight: a discount d in (0, 1), with probability proportional to d^(i-t-1) (nearer goals more
        often); None: uniform; ``"auto"``: 0.9 with Discrete actions (mean offset about 10 steps), uniform with Box
        actions, whose goals at rest are the states the agent stops at late in an episode (the sweeps in the docs
        measured both choices).
    :param gamma: discount of the L_o weight gamma^(T - t) (0.98 = 1 - 1/T at T = 50).
    :param train_freq: collect this many steps (or ``(n, "episode")``) between updates. The paper states no update
        rate; the default 4 (one gradient step per 4 env steps) is the measured choice (the docs' sweeps).
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param alpha: weight of the regularising negatives in L+ (0.2, appendix B).
    :param action_noise: Box actions only: noise added to the actor's action when collecting (an SB3
        ``ActionNoise``); None, the paper's reading, collects with the deterministic actor.
    :param policy_delay: Box actions only: the actor takes its step (eq. 11) once every ``policy_delay``
        gradient steps of Q (1, the paper's reading: every step).
    :param tau: Box actions only: Polyak rate of the target actor whose action is eq. 10's negative
        (1.0, the paper's reading: the actor itself).
    :param beta_plus: beta_1, weight of L+ in eq. 5 (0 gives the original-goals-only ablation).
    :param beta_original: beta_2, weight of L_o in eq. 5 (0 gives the relabelled-goals-only ablation).
    :param distance_class: the distance giving the L_o targets: a ``GoalDistance`` class or a name of
        ``sb3_gcslnf.distances.DISTANCES`` (``"learned"`` = p_phi, ``"simclr_tt"``, ``"successor"``).
    :param distance_kwargs: its keyword arguments (e.g. ``threshold`` n = 5, ``net_arch``). ``normalize_inputs``
        has the same default as the policy's (below).
    :param distance_interval: the distance takes its gradient step (eq. 9) once every ``distance_interval``
        steps of Q (1: every step; the paper trains both together and says no more).
    :param compile_mode: None (eager), or a ``torch.compile`` mode for every network of the policy and the distance
        (``"reduce-overhead"``: CUDA graphs on a GPU, where a batch-256 step is launch-bound; on a CPU it compiles
        without gaining). Compiled in place, so saved models load with or without it.
    :param replay_buffer_class: an ``EpisodeReplayBuffer`` (sub)class (the default).
    :param replay_buffer_kwargs: its keyword arguments.
    :param policy_kwargs: the policy's keyword arguments (``net_arch`` [400, 300], ``activation_fn`` SiLU, ...).
        ``normalize_inputs`` (not in the paper) defaults to True where the observation or goal space has an
        infinite bound (Fetch), False where both are bounded (every other env here): inputs of unknown scale
        go to the networks scaled by their running mean and std, clipped.
    :param stats_window_size: episodes in the rollout/ means of the logger.
    :param tensorboard_log: TensorBoard log folder (None: no TensorBoard).
    :param verbose: 0 silent, 1 info, 2 debug.
    :param seed: seed of numpy, torch, the env and the action space.
    :param device: torch device ("auto": CUDA when available).
    :param _init_setup_model: build the networks now (False only inside ``load``).
    """

    policy_aliases: ClassVar = {"MultiInputPolicy": cast(type[BasePolicy], MultiInputPolicy)}  # __new__ builds a concrete one
    min_episodes_to_train: ClassVar[int] = 2  # D-2 pairs come from two different episodes
    policy: GCSLNFPolicy
    distance: GoalDistance

    def __init__(
        self,
        policy: str | type[GCSLNFPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        learning_starts: int = 0,
        batch_size: int = 256,
        gamma: float = 0.98,
        train_freq: int | tuple[int, str] = 4,
        gradient_steps: int = 1,
        alpha: float = 0.2,
        action_noise: ActionNoise | None = None,
        policy_delay: int = 1,
        tau: float = 1.0,
        beta_plus: float = 1.0,
        beta_original: float = 1.0,
        distance_class: str | type[GoalDistance] = LearnedDistance,
        distance_kwargs: dict[str, Any] | None = None,
        distance_interval: int = 1,
        original_batch_fraction: float = 0.5,
        future_discount: float | str | None = "auto",
        compile_mode: str | None = None,
        replay_buffer_class: type[EpisodeReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ):
        check_hyperparameters(type(self).__name__, locals())
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size=buffer_size,
            learning_starts=learning_starts,
            batch_size=batch_size,
            gamma=gamma,
            train_freq=train_freq,
            gradient_steps=gradient_steps,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            action_noise=action_noise,
            tau=tau,
        )
        self.alpha = alpha
        self.policy_delay = policy_delay
        self.beta_plus = beta_plus
        self.beta_original = beta_original
        self.distance_class = distance_class_of(distance_class)
        self.distance_kwargs = distance_kwargs or {}
        self.distance_interval = distance_interval
        self.original_batch_fraction = original_batch_fraction
        self.future_discount = future_discount
        self.compile_mode = compile_mode
        if _init_setup_model:  # not inside ``load``: a loaded model keeps the kwargs it was saved with
            self._default_input_normalization()
            self._setup_model()

    def _default_input_normalization(self) -> None:
        """Where the observation or goal space is unbounded, scale the inputs of the policy's networks and of the
        distance (if it takes ``normalize_inputs``) by their running statistics, unless their kwargs say otherwise.
        The paper does not say how it scales Fetch's inputs; unscaled, most Fetch Reach seeds end at a corner."""
        normalize = unbounded(self.observation_space["observation"], self.observation_space["desired_goal"])
        self.policy_kwargs = {"normalize_inputs": normalize, **self.policy_kwargs}
        if "normalize_inputs" in inspect.signature(self.distance_class).parameters:
            self.distance_kwargs = {"normalize_inputs": normalize, **self.distance_kwargs}

    def _setup_model(self) -> None:
        if self.future_discount == "auto":
            self.future_discount = None if isinstance(self.action_space, spaces.Box) else 0.9
        self._check_box_only_options()
        super()._setup_model()
        goal_dim = spaces.flatdim(self.observation_space["desired_goal"])
        self.distance = self.distance_class(goal_dim, self.lr_schedule, **self.distance_kwargs).to(self.device)
        if self.compile_mode is not None:
            for network in (*self.policy.children(), *self.distance.children()):
                if isinstance(network, nn.Sequential):
                    network.compile(mode=self.compile_mode)  # in place: the state dict keeps its keys

    def _check_box_only_options(self) -> None:
        """The actor's options (eq. 10-11) are refused with Discrete actions, which have no actor."""
        box_only = {
            "action_noise": self.action_noise is not None,
            "policy_delay": self.policy_delay != 1,
            "tau": self.tau != 1.0,
        }
        used = [name for name, is_set in box_only.items() if is_set]
        if used and not isinstance(self.action_space, spaces.Box):
            raise ValueError(f"{', '.join(used)}: only for Box actions (the actor of eq. 10-11), not {self.action_space}")

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        return [*state_dicts, "distance", "distance.optimizer"], variables

    def _optimizers(self) -> list[th.optim.Optimizer]:
        return [*super()._optimizers(), self.distance.optimizer]

    # ------------------------------------------------------------------ training
    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        n_original = max(int(batch_size * self.original_batch_fraction), 1)
        future_discount = cast(float | None, self.future_discount)  # "auto" resolved and checked by _setup_model
        hindsight = self.replay_buffer.sample_hindsight(
            max(batch_size - n_original, 1), self._vec_normalize_env, future_discount
        )
        original = self.replay_buffer.sample_original(n_original, self._vec_normalize_env)
        self.policy.update_normalizers(hindsight, original)
        logits = self.policy.feedback_logits(hindsight, original)
        plus = loss_plus(logits.hindsight_taken, logits.hindsight_negatives, self.alpha)
        if self._n_updates % self.distance_interval == 0:  # eq. 9 on its batch; the L_o targets from p before its update
            distance_batch = self.distance.sample(self.replay_buffer, batch_size, self._vec_normalize_env)
            distance_loss, targets = self.distance.loss_and_proximity(
                distance_batch, original.final_achieved_goals, original.desired_goals
            )
        else:
            distance_loss = None
            with th.no_grad():
                targets = self.distance.proximity(original.final_achieved_goals, original.desired_goals)
        original_loss = loss_original(logits.original_taken, targets, original.steps_to_end, self.gamma)
        total = feedback_loss(plus, original_loss, self.beta_plus, self.beta_original)
        optimizers = [self.policy.q_optimizer] + ([] if distance_loss is None else [self.distance.optimizer])
        for optimizer in optimizers:  # Q and p have disjoint parameters: one backward pass serves both
            optimizer.zero_grad(set_to_none=True)
        (total if distance_loss is None else total + distance_loss).backward()
        for optimizer in optimizers:
            optimizer.step()
        logs = self._logs(plus, original_loss, distance_loss)
        if self._n_updates % self.policy_delay == 0:  # eq. 11 once every policy_delay steps of Q
            logs.update(self.policy.actor_step(hindsight, original, self.tau))
        return logs

    @staticmethod
    def _logs(plus: th.Tensor, original: th.Tensor, distance: th.Tensor | None) -> dict[str, float]:
        plus_value, original_value = plus.item(), original.item()
        logs = {
            "loss_plus": plus_value,
            "loss_original": original_value,
            "original_fraction": original_value / max(original_value + plus_value, 1e-12),  # figure 7
        }
        return logs if distance is None else {**logs, "loss_distance": distance.item()}

    # ------------------------------------------------------------------ inspection
    def predict_proximity(self, x: np.ndarray, x_prime: np.ndarray) -> np.ndarray:
        """The distance function p(x, x') in [0, 1] (1 = close), one value per pair.

        :param x: goals as the networks see them (normalised when training used a ``VecNormalize``), one of the
            goal space's shape or a batch of them, shape ``(batch, *goal_shape)``; finite.
        :param x_prime: the goals each row of ``x`` is compared with, as many and in the same form.
        """
        x_batch, x_prime_batch = (self._goal_batch(goals, name) for goals, name in ((x, "x"), (x_prime, "x_prime")))
        if len(x_batch) != len(x_prime_batch):
            raise ValueError(f"x and x_prime must hold as many goals, got {len(x_batch)} and {len(x_prime_batch)}")
        with th.no_grad():
            return self.distance.proximity(x_batch, x_prime_batch).cpu().numpy()

    def _goal_batch(self, goals: np.ndarray, name: str) -> th.Tensor:
        """A (batch, *goal_shape) float tensor of ``goals``, or a ValueError naming what is wrong with them."""
        shape = self.observation_space["desired_goal"].shape
        array = np.array(goals, dtype=np.float32)  # a copy: any strides, any sequence of numbers
        if array.shape == shape:
            array = array[None]
        if array.shape[1:] != shape:
            raise ValueError(f"{name} must be a goal of shape {shape} or a batch of them, got shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} contains NaN or inf")
        return th.as_tensor(array, device=self.device)
