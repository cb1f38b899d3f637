"""Shared by W-GCSL and HER A2C: a TD-learned value V(s, g) on goal-relabelled transitions and its advantage."""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3.common.utils import polyak_update

from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.goal_transitions import GoalTransitionBuffer, GoalTransitions
from sb3_gcslnf.common.torch_layers import minimise
from sb3_gcslnf.common.value_policies import ActorValuePolicy


def td_targets(rewards: th.Tensor, next_values: th.Tensor, terminated: th.Tensor, gamma: float) -> th.Tensor:
    """Eq. 16 / 19: r_t + gamma * V(s_{t+1}, g), without bootstrapping from a terminal state; all shapes (B,)."""
    return rewards + gamma * (1.0 - terminated.float()) * next_values


def td_value_loss(values: th.Tensor, targets: th.Tensor) -> th.Tensor:
    """Eq. 16 / 19: E[(r_t + gamma * V(s_{t+1}, g) - V(s_t, g))^2], from V(s_t, g) and the targets, shapes (B,)."""
    return (targets - values).pow(2).mean()


class GoalTDAlgorithm(GoalConditionedAlgorithm):
    """Per gradient step: transitions with relabelled goals (``sample_goal_transitions``), rewards from
    ``_rewards``, TD targets from the target value network, the advantage A = target - V(s_t, g)
    (detached) for the subclass's ``_actor_loss``, the TD loss on V, then a Polyak update of the target.

    Subclasses set ``relabel_fraction`` and ``tau`` and implement ``_actor_loss``.
    """

    buffer_class = GoalTransitionBuffer
    policy: ActorValuePolicy
    replay_buffer: GoalTransitionBuffer
    relabel_fraction: float
    tau: float

    def reads_env_reward(self) -> bool:
        return True  # the rewards of _rewards

    def _rewards(self, next_achieved_goals: np.ndarray, goals: np.ndarray) -> np.ndarray:
        """The env's ``compute_reward(achieved goal of s_{t+1}, g)``, one batched call (needs an env)."""
        if self.env is None:
            name = type(self).__name__
            raise RuntimeError(f"{name} needs an env to compute rewards: pass env= to load() or call set_env()")
        infos = np.array([{} for _ in range(len(goals))])
        rewards = self.env.env_method("compute_reward", next_achieved_goals, goals, infos, indices=[0])[0]
        return np.asarray(rewards, dtype=np.float32)

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        batch = self.replay_buffer.sample_goal_transitions(
            batch_size, self.relabel_fraction, self._rewards, self._vec_normalize_env
        )
        values = self.policy.value(batch.observations, batch.goals)
        with th.no_grad():
            next_values = self.policy.value(batch.next_observations, batch.goals, target=True)
            targets = td_targets(batch.rewards, next_values, batch.terminated, self.gamma)
        advantages = (targets - values).detach()
        log_pi = self.policy.log_policy(batch.observations, batch.goals)
        actor_loss, logs = self._actor_loss(log_pi, advantages, batch)
        value_loss = td_value_loss(values, targets)
        minimise(actor_loss + value_loss, self._optimizers())  # disjoint networks: the same as two separate updates
        polyak_update(self.policy.value_net.parameters(), self.policy.value_target.parameters(), self.tau)
        losses = {"actor_loss": actor_loss.item(), "value_loss": value_loss.item()}
        return {**losses, "advantage": advantages.mean().item(), **logs}

    def _actor_loss(
        self, log_pi: th.Tensor, advantages: th.Tensor, batch: GoalTransitions
    ) -> tuple[th.Tensor, dict[str, float]]:
        """The policy's loss and extra values to log, from log pi(. | s_t, g) of every action, shape
        (B, n_actions), and the detached advantages, shape (B,)."""
        raise NotImplementedError
