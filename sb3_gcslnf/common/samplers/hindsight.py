"""Samplers of the policy's tuples: hindsight tuples (eq. 1) and original-goal tuples (eq. 3)."""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.episode_storage import EpisodeStorage
from sb3_gcslnf.common.samples import HindsightSamples, OriginalGoalSamples


def check_future_discount(discount: Any) -> None:
    """A hindsight goal's offset discount is None (uniform offsets) or lies in (0, 1)."""
    is_number = isinstance(discount, (int, float)) and not isinstance(discount, bool)
    if discount is not None and not (is_number and 0.0 < discount < 1.0):
        raise ValueError(f"future_discount must be in (0, 1) or None, got {discount!r}")


class HindsightSampler(EpisodeStorage):
    """``sample_hindsight`` and ``sample_original`` on the buffer's finished episodes."""

    def sample_hindsight(
        self, batch_size: int, env: VecNormalize | None = None, future_discount: float | None = None
    ) -> HindsightSamples:
        """Hindsight tuples of eq. 1: the goal is a strictly later achieved goal, state i ~ U{t+1..T}, or
        i - t truncated-geometric with ``future_discount`` (as the original Contrastive RL samples goals)."""
        index = self.sample_transitions(batch_size)
        future_state = self._future_states(index, future_discount)
        observations, actions = self._observation_and_action(index, env)
        goals = self._goals(self.achieved_goals(index, future_state), env)
        return self._to_samples(HindsightSamples, observations, actions, goals)

    def sample_original(self, batch_size: int, env: VecNormalize | None = None) -> OriginalGoalSamples:
        """Original-goal tuples of eq. 3 with the episode's final achieved goal and T - t."""
        index = self.sample_transitions(batch_size)
        observations, actions = self._observation_and_action(index, env)
        return self._to_samples(
            OriginalGoalSamples,
            observations,
            actions,
            self._goals(self.observations["desired_goal"][index.position, index.env], env),
            self._goals(self.achieved_goals(index, index.length), env),
            index.length - index.step,
        )
