"""HER A2C: off-policy advantage actor-critic on relabelled and original goals (paper appendix A, eq. 15-16)."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_gcslnf.common.goal_transitions import GoalTransitions
from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.td_algorithm import GoalTDAlgorithm
from sb3_gcslnf.common.value_policies import taken_log_probabilities
from sb3_gcslnf.her_a2c.buffer import BEHAVIOUR_LOG_PROB, HerA2CReplayBuffer
from sb3_gcslnf.her_a2c.losses import a2c_actor_loss, normalized, policy_entropy, truncated_importance_ratios
from sb3_gcslnf.her_a2c.policies import HerA2CPolicy, MultiInputPolicy

REWARD_TYPES = ("inverse_l2", "env")


class HerA2C(GoalTDAlgorithm):
    """Actor loss -log pi(a_t | s_t, g) * A (eq. 15), A = r + gamma V_target(s', g) - V(s, g) held fixed,
    critic TD loss (eq. 16), on replayed transitions whose goal is a future achieved goal of the same
    episode (a fraction ``relabel_fraction``, HER's "future" strategy) or the original desired goal.
    Collection samples actions from the softmax policy; ``predict(deterministic=True)`` takes the argmax.
    Each replayed row of eq. 15 is weighed by its importance ratio against the policy that took the action,
    truncated at 1 (the paper's text has no such weight; without it the softmax collapses to one action).

    :param policy: ``"MultiInputPolicy"`` or ``HerA2CPolicy``.
    :param env: a goal env with Discrete actions, its id, or None (only for ``load``; training needs the env
        when ``reward_type="env"``).
    :param learning_rate: Adam learning rate of policy and value (1e-3, appendix B), or a schedule.
    :param buffer_size: transitions kept, FIFO over whole episodes.
    :param learning_starts: steps collected before training (0: the softmax policy explores from the start).
    :param batch_size: transitions per gradient step.
    :param reward_type: ``"inverse_l2"`` (default, the paper's): r = 1 / (1 + ||ag(s_{t+1}) - g||_2), computed
        by the algorithm from the goals, so any goal env works as it is; ``"env"``: the env's own
        ``compute_reward`` (e.g. a ``sb3_gcslnf`` env made with ``reward_type="inverse_l2"`` gives the same).
        The reward is that of the state reached by a_t, as in Gymnasium goal envs.
    :param gamma: discount (0.99).
    :param relabel_fraction: share of rows with a relabelled goal (0.8, as HER with 4 future goals per transition).
    :param tau: Polyak coefficient of the target value network per gradient step (0.05; 1: the TD
        target uses the current V, as eq. 16 is written).
    :param ent_coef: weight of an entropy bonus subtracted from eq. 15 (0: the paper's loss; not in the paper,
        as SB3's A2C has it).
    :param importance_clip: weigh each row of eq. 15 by min(clip, pi(a_t) / mu(a_t)), mu the policy that took the
        action (recorded in the buffer when it was stored); 1.0 by default; None: eq. 15 as written.
    :param normalize_advantage: standardise the advantages over each batch before eq. 15 (False).
    :param train_freq: collect this many steps (or ``(n, "episode")``) between updates.
    :param gradient_steps: gradient steps per update; -1: one per env step collected.
    :param replay_buffer_class: a ``HerA2CReplayBuffer`` (sub)class (the default: the behaviour log-probabilities
        of eq. 15's importance ratios are stored with the transitions).
    :param replay_buffer_kwargs: its keyword arguments.
    :param policy_kwargs: the policy's keyword arguments (``net_arch`` [400, 300], ``activation_fn`` SiLU, ...).
    :param stats_window_size: episodes in the rollout/ means of the logger.
    :param tensorboard_log: TensorBoard log folder (None: no TensorBoard).
    :param verbose: 0 silent, 1 info, 2 debug.
    :param seed: seed of numpy, torch, the env and the action space.
    :param device: torch device ("auto": CUDA when available).
    :param _init_setup_model: build the networks now (False only inside ``load``).
    """

    policy_aliases: ClassVar = {"MultiInputPolicy": cast(type[BasePolicy], MultiInputPolicy)}  # __new__ builds a concrete one
    buffer_class = HerA2CReplayBuffer
    policy: HerA2CPolicy
    action_space: spaces.Discrete  # its only policy's

    def __init__(
        self,
        policy: str | type[HerA2CPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        learning_starts: int = 0,
        batch_size: int = 256,
        gamma: float = 0.99,
        reward_type: str = "inverse_l2",
        relabel_fraction: float = 0.8,
        tau: float = 0.05,
        ent_coef: float = 0.0,
        importance_clip: float | None = 1.0,
        normalize_advantage: bool = False,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = -1,
        replay_buffer_class: type[HerA2CReplayBuffer] | None = None,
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
        if reward_type not in REWARD_TYPES:
            raise ValueError(f"reward_type must be one of {REWARD_TYPES}, got {reward_type!r}")
        self.reward_type = reward_type  # before the env's check: only reward_type="env" reads compute_reward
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
            tau=tau,
        )
        self.relabel_fraction = relabel_fraction
        self.ent_coef = ent_coef
        self.importance_clip = importance_clip
        self.normalize_advantage = normalize_advantage
        if _init_setup_model:
            self._setup_model()

    def reads_env_reward(self) -> bool:
        return self.reward_type == "env"

    def _rewards(self, next_achieved_goals: np.ndarray, goals: np.ndarray) -> np.ndarray:
        if self.reward_type == "env":
            return super()._rewards(next_achieved_goals, goals)
        distance = np.linalg.norm((next_achieved_goals - goals).reshape(len(goals), -1), axis=1)  # goals of any shape
        return (1.0 / (1.0 + distance)).astype(np.float32)

    def _actor_loss(
        self, log_pi: th.Tensor, advantages: th.Tensor, batch: GoalTransitions
    ) -> tuple[th.Tensor, dict[str, float]]:
        log_probs = taken_log_probabilities(log_pi, batch.actions)
        advantages = normalized(advantages) if self.normalize_advantage else advantages
        weights = None
        if self.importance_clip is not None:
            assert batch.behaviour_log_probs is not None  # HerA2CReplayBuffer records them
            weights = truncated_importance_ratios(log_probs, batch.behaviour_log_probs, self.importance_clip)
        entropy = policy_entropy(log_pi)
        loss = a2c_actor_loss(log_probs, advantages, weights) - self.ent_coef * entropy
        logs = {"entropy": entropy.item(), "log_prob": log_probs.mean().item()}
        if weights is not None:
            logs["importance_ratio"] = weights.mean().item()
        return loss, logs

    def _store_transition(self, replay_buffer, buffer_action, new_obs, reward, dones, infos) -> None:
        """SB3's, with log mu(a_t | s_t, g) of each action taken (the softmax's, or uniform before
        ``learning_starts``) handed to the buffer for the importance ratios."""
        if self.num_timesteps < self.learning_starts:
            log_probs = np.full(len(infos), -np.log(self.action_space.n))
        else:
            assert self._last_obs is not None  # collect_rollouts stores transitions after an observation
            observation = cast(dict[str, th.Tensor], self.policy.obs_to_tensor(self._last_obs)[0])  # a goal env's Dict
            with th.no_grad():
                log_pi = self.policy.log_policy(observation["observation"], observation["desired_goal"])
                actions = th.as_tensor(buffer_action, device=self.device)
                log_probs = taken_log_probabilities(log_pi, actions).cpu().numpy()
        infos = [{**info, BEHAVIOUR_LOG_PROB: float(log_prob)} for info, log_prob in zip(infos, log_probs, strict=True)]
        super()._store_transition(replay_buffer, buffer_action, new_obs, reward, dones, infos)
