"""Contrastive goal-conditioned RL (paper appendix A, eq. 20-21), the CGCRL baseline of Tables 3-4."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import torch as th
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.torch_layers import minimise
from sb3_gcslnf.crl.losses import binary_nce_loss, logits_accuracy, logsumexp_penalty
from sb3_gcslnf.crl.policies import ContinuousContrastivePolicy, ContrastivePolicy, DiscreteContrastivePolicy, MultiInputPolicy


class ContrastiveRL(GoalConditionedAlgorithm):
    """Contrastive GCRL: the critic f(s, a, g) = phi(s, a)^T psi(g) is trained by binary NCE (eq. 20) and the
    policy picks the action maximising f for the goal (eq. 21). No reward is used.

    Per gradient step, ``batch_size`` hindsight tuples (s_t, a_t, g = achieved goal at t + i, i ~ U{1..T-t})
    give the (B, B) logits matrix f(s_i, a_i, g_j): the diagonal are the positives, every other row's goal a
    negative. Box actions: a deterministic actor pi(s, g) is then trained on the same rows (states and hindsight
    goals, as in the CRL original, whose goals are future states too) to maximise f(s, pi(s, g), g).
    Discrete actions: no actor, the policy is argmax_a f(s, a, g).

    Collection follows the policy from the first step (argmax for Discrete, pi(s, g) for Box), plus
    ``action_noise`` on Box actions if given (none by default; the paper names no exploration noise).

    :param policy: ``"MultiInputPolicy"`` or a policy class (``DiscreteContrastivePolicy``,
        ``ContinuousContrastivePolicy``).
    :param env: a goal env (Dict observation with ``observation``, ``achieved_goal``, ``desired_goal``), its
        id, or None (only for ``load``).
    :param learning_rate: Adam learning rate of critic and actor, or a schedule. The paper gives its 1e-3 for
        GCSL-NF only; 3e-4 is the original CRL's (with ``future_discount=0.5`` the measured choice, the docs' sweeps).
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param learning_starts: steps taken with uniformly random actions before the policy acts (0).
    :param batch_size: rows of the logits matrix (and of the actor batch); at least 2.
    :param train_freq: collect this many steps (or ``(n, "episode")``) between updates.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param action_noise: SB3 ``ActionNoise`` added to Box actions during collection.
    :param logsumexp_coef: weight of ``logsumexp_penalty`` added to eq. 20 (0: eq. 20 as written; the
        original CRL code has such a term).
    :param future_discount: the paper names no distribution of the positive goals: a discount d in (0, 1) takes
        the goal k steps ahead with probability proportional to d^(k-1), as the original CRL samples them (0.5:
        a local critic, whose argmax over one step's actions is not drowned by far futures); None: uniform over
        the episode's later states.
    :param replay_buffer_class: an ``EpisodeReplayBuffer`` (sub)class (the default).
    :param replay_buffer_kwargs: its keyword arguments.
    :param policy_kwargs: e.g. ``net_arch`` ([400, 300]), ``activation_fn`` (SiLU), ``representation_dim`` (64).
    :param stats_window_size: episodes in the rollout/ means of the logger.
    :param tensorboard_log: TensorBoard log folder (None: no TensorBoard).
    :param verbose: 0 silent, 1 info, 2 debug.
    :param seed: seed of numpy, torch, the env and the action space.
    :param device: torch device ("auto": CUDA when available).
    :param _init_setup_model: build the networks now (False only inside ``load``).
    """

    policy_aliases: ClassVar = {"MultiInputPolicy": cast(type[BasePolicy], MultiInputPolicy)}  # __new__ builds a concrete one
    min_episodes_to_train: ClassVar[int] = 2  # negatives should come from other episodes
    policy: ContrastivePolicy

    def __init__(
        self,
        policy: str | type[DiscreteContrastivePolicy | ContinuousContrastivePolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 3e-4,
        buffer_size: int = 1_000_000,
        learning_starts: int = 0,
        batch_size: int = 256,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = -1,
        action_noise: ActionNoise | None = None,
        logsumexp_coef: float = 0.0,
        future_discount: float | None = 0.5,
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
        if batch_size < 2:
            raise ValueError(f"binary NCE needs other rows as negatives: batch_size must be at least 2, got {batch_size}")
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size=buffer_size,
            learning_starts=learning_starts,
            batch_size=batch_size,
            gamma=0.99,  # unused: the goals' discount is future_discount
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
        )
        self.logsumexp_coef = logsumexp_coef
        self.future_discount = future_discount
        if _init_setup_model:
            self._setup_model()

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        hindsight = self.replay_buffer.sample_hindsight(batch_size, self._vec_normalize_env, self.future_discount)
        logits = self.policy.critic_logits(hindsight.observations, hindsight.actions, hindsight.goals)
        critic_loss = binary_nce_loss(logits)
        if self.logsumexp_coef:
            critic_loss = critic_loss + self.logsumexp_coef * logsumexp_penalty(logits)
        minimise(critic_loss, [self.policy.critic_optimizer])
        logs = {"critic_loss": critic_loss.item(), "logits_accuracy": logits_accuracy(logits.detach()).item()}
        return {**logs, **self.policy.actor_step(hindsight)}
