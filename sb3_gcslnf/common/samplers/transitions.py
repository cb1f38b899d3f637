"""Samplers of TD transitions with relabelled goals (W-GCSL, HER A2C) and of state transitions (successor)."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.episode_storage import EpisodeStorage, normalised
from sb3_gcslnf.common.samples import GoalTransitions, RewardFunction, StateTransitions


class TransitionSampler(EpisodeStorage):
    """``sample_goal_transitions`` and ``sample_state_transitions`` on the buffer's finished episodes."""

    def sample_goal_transitions(
        self, batch_size: int, relabel_fraction: float, reward_function: RewardFunction, env: VecNormalize | None = None
    ) -> GoalTransitions:
        """Transitions of finished episodes; each row is relabelled with probability ``relabel_fraction``
        with a future achieved goal, state i ~ U{t+1..T} (HER's "future" strategy), else keeps its desired goal.
        ``reward_function(next achieved goals, goals)`` gives the rewards, one batched call on raw numpy goals."""
        index = self.sample_transitions(batch_size)
        relabelled = np.random.rand(batch_size) < relabel_fraction
        future_state = self._future_states(index)
        observations, actions = self._observation_and_action(index, env)
        desired = self.observations["desired_goal"][index.position, index.env]
        goals = np.where(_rows_mask(relabelled, desired.ndim), self.achieved_goals(index, future_state), desired)
        next_achieved_goals = self.next_observations["achieved_goal"][index.position, index.env]
        rewards = np.asarray(reward_function(next_achieved_goals, goals), dtype=np.float32)
        next_observations = self.next_observations["observation"][index.position, index.env]
        return self._to_samples(
            GoalTransitions,
            observations,
            actions,
            normalised(next_observations, "observation", env),
            self._goals(goals, env),
            self._goals(next_achieved_goals, env),
            rewards if env is None else env.normalize_reward(rewards).astype(np.float32),
            np.where(relabelled, future_state - index.step, 0),
            relabelled,
            self._terminated(index),
            self.behaviour_log_probs[index.position, index.env],
        )

    def sample_state_transitions(self, batch_size: int, env: VecNormalize | None = None) -> StateTransitions:
        """Achieved goals of (s_t, s_{t+1}) of uniform transitions, of a uniform state of the same episode,
        and whether the env terminated at t + 1."""
        index = self.sample_transitions(batch_size)
        return self._to_samples(
            StateTransitions,
            self._goals(self.achieved_goals(index, index.step), env),
            self._goals(self.achieved_goals(index, index.step + 1), env),
            self._goals(self.achieved_goals(index, self._uniform_states(index)), env),
            self._terminated(index),
        )


def _rows_mask(mask: np.ndarray, ndim: int) -> np.ndarray:
    """A per-row boolean mask shaped to broadcast over arrays of ``ndim`` dimensions."""
    return mask.reshape(-1, *([1] * (ndim - 1)))
