"""GCSL-NF: goal-conditioned supervised learning with negative feedback (paper section 3, 5.4.1)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.distance import GoalDistance, LearnedDistance
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.policies import ContinuousGoalPolicy, DiscreteGoalPolicy
from sb3_gcslnf.gcslnf.losses import actor_loss, loss_original, loss_plus_continuous, loss_plus_discrete


class GCSLNF(GoalConditionedAlgorithm):
    """GCSL-NF for Discrete (logistic Q heads) and Box (logistic critic + deterministic actor) actions.

    It collects greedily from the first step (exploration comes from the negative feedback) and, per
    gradient step, imitates hindsight tuples (L+, eq. 2 / 10), pulls Q(a_t | s_t, g) for the original
    goal towards p(s_T, g) (L_o, eq. 4), combines them as beta_plus * L+ + beta_original * L_o (eq. 5)
    and trains the distance function p (eq. 9). No reward is used.

    :param policy: ``"MultiInputPolicy"`` or a policy class.
    :param env: a goal env (Dict observation with ``observation``, ``achieved_goal``, ``desired_goal``).
    :param learning_rate: Adam learning rate of every network (1e-3, appendix B).
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param learning_starts: steps collected before training; 0: greedy from the start, training begins
        once the buffer holds two finished episodes.
    :param batch_size: rows per network and gradient step: the policy sees half hindsight tuples and half
        original-goal tuples, the distance ``batch_size`` pairs (a third of each kind).
    :param gamma: discount of the L_o weight gamma^(T - t) (0.98 = 1 - 1/T at T = 50).
    :param train_freq: collect this many steps between updates.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param alpha: weight of the regularising negatives in L+ (0.2, appendix B).
    :param beta_plus: beta_1, weight of L+ in eq. 5 (0 gives the original-goals-only ablation).
    :param beta_original: beta_2, weight of L_o in eq. 5 (0 gives the relabelled-goals-only ablation).
    :param distance_class: the distance function giving the L_o targets (``LearnedDistance`` = p_phi).
    :param distance_kwargs: its keyword arguments (e.g. ``threshold`` n = 5).
    :param torch_threads: torch threads for this process (1); None leaves torch's settings alone.
    """

    policy_classes: ClassVar = {spaces.Discrete: DiscreteGoalPolicy, spaces.Box: ContinuousGoalPolicy}
    min_episodes_to_train: ClassVar[int] = 2  # D-2 pairs come from two different episodes
    distance: GoalDistance

    def __init__(
        self,
        policy: str | type[DiscreteGoalPolicy | ContinuousGoalPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        learning_starts: int = 0,
        batch_size: int = 256,
        gamma: float = 0.98,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = -1,
        alpha: float = 0.2,
        beta_plus: float = 1.0,
        beta_original: float = 1.0,
        distance_class: type[GoalDistance] = LearnedDistance,
        distance_kwargs: dict[str, Any] | None = None,
        replay_buffer_class: type[EpisodeReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        torch_threads: int | None = 1,
        _init_setup_model: bool = True,
    ):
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
            torch_threads=torch_threads,
        )
        self.alpha = alpha
        self.beta_plus = beta_plus
        self.beta_original = beta_original
        self.distance_class = distance_class
        self.distance_kwargs = distance_kwargs or {}
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        super()._setup_model()
        goal_dim = spaces.flatdim(self.observation_space["desired_goal"])
        self.distance = self.distance_class(goal_dim, self.lr_schedule, **self.distance_kwargs).to(self.device)

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        return state_dicts + ["distance", "distance.optimizer"], variables

    def _optimizers(self) -> list[th.optim.Optimizer]:
        return super()._optimizers() + [self.distance.optimizer]

    # ------------------------------------------------------------------ training
    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        if isinstance(self.action_space, spaces.Discrete):
            return self._discrete_step(batch_size)
        return self._continuous_step(batch_size)

    def _sample(self, batch_size: int) -> dict[str, th.Tensor]:
        """``batch_size`` rows for the policy: hindsight tuples first, then original-goal tuples (half each)."""
        n_original = batch_size // 2
        hindsight = self.replay_buffer.sample_hindsight(batch_size - n_original)
        original = self.replay_buffer.sample_original(n_original)
        arrays = {
            "observations": np.concatenate([hindsight.observations, original.observations]),
            "goals": np.concatenate([hindsight.goals, original.desired_goals]),
            "actions": np.concatenate([hindsight.actions, original.actions]),
            "final_achieved_goals": original.final_achieved_goals,
            "steps_to_end": original.steps_to_end,
        }
        return {key: self._as_tensor(value) for key, value in arrays.items()}

    def _distance_loss_and_targets(self, batch: dict[str, th.Tensor], batch_size: int) -> tuple[th.Tensor, th.Tensor]:
        """The distance's loss (eq. 9) on ``batch_size`` pairs and the L_o targets p(s_T, g) (eq. 4),
        evaluated before the distance's update."""
        pairs = self.distance.sample(self.replay_buffer, batch_size)
        n_original = len(batch["steps_to_end"])
        desired_goals = batch["goals"][-n_original:]
        return self.distance.loss_and_proximity(pairs, batch["final_achieved_goals"], desired_goals)

    def _logs(self, plus: th.Tensor, original: th.Tensor, distance: th.Tensor) -> dict[str, float]:
        plus_value, original_value = plus.item(), original.item()
        return {
            "loss_plus": plus_value,
            "loss_original": original_value,
            "loss_distance": distance.item(),
            "original_fraction": original_value / max(original_value + plus_value, 1e-12),
        }

    def _discrete_step(self, batch_size: int) -> dict[str, float]:
        batch = self._sample(batch_size)
        distance_loss, targets = self._distance_loss_and_targets(batch, batch_size)
        n_hindsight = batch_size - len(targets)
        logits = self.policy.action_logits(batch["observations"], batch["goals"])
        actions = batch["actions"].long().view(-1)
        plus = loss_plus_discrete(logits[:n_hindsight], actions[:n_hindsight], self.alpha)
        taken = logits[n_hindsight:].gather(1, actions[n_hindsight:, None]).squeeze(1)
        original = loss_original(taken, targets, batch["steps_to_end"], self.gamma)
        total = self.beta_plus * plus + self.beta_original * original + distance_loss
        self._minimise(total, [self.policy.optimizer, self.distance.optimizer])
        return self._logs(plus, original, distance_loss)

    def _continuous_step(self, batch_size: int) -> dict[str, float]:
        batch = self._sample(batch_size)
        distance_loss, targets = self._distance_loss_and_targets(batch, batch_size)
        n_hindsight = batch_size - len(targets)
        state_goal = self.policy.state_goal(batch["observations"], batch["goals"])
        policy_actions = self.policy.actor(state_goal)
        critic_logits = self.policy.critic_logits(
            th.cat([state_goal, state_goal[:n_hindsight]]),
            th.cat([batch["actions"], policy_actions[:n_hindsight].detach()]),
        )
        taken_hindsight, taken_original, policy_hindsight = critic_logits.split([n_hindsight, len(targets), n_hindsight])
        plus = loss_plus_continuous(taken_hindsight, policy_hindsight, self.alpha)
        original = loss_original(taken_original, targets, batch["steps_to_end"], self.gamma)
        total = self.beta_plus * plus + self.beta_original * original + distance_loss
        self._minimise(total, [self.policy.critic_optimizer, self.distance.optimizer])

        actor = actor_loss(self.policy.critic_logits(state_goal, policy_actions))
        self._minimise(actor, [self.policy.actor_optimizer])
        return {**self._logs(plus, original, distance_loss), "actor_loss": actor.item()}

    # ------------------------------------------------------------------ inspection
    def predict_proximity(self, x: np.ndarray, x_prime: np.ndarray) -> np.ndarray:
        """The distance function p(x, x') in [0, 1] (1 = close) on batches of goals, shape (batch, goal_dim)."""
        x, x_prime = np.atleast_2d(x), np.atleast_2d(x_prime)
        if x.shape != x_prime.shape:
            raise ValueError(f"x and x_prime must have the same shape, got {x.shape} and {x_prime.shape}")
        with th.no_grad():
            return self.distance.proximity(self._as_tensor(x), self._as_tensor(x_prime)).cpu().numpy()
