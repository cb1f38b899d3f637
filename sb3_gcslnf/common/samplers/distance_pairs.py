"""Samplers of goal pairs for a learned distance (eq. 6-8) and of states for the successor distance."""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.episode_storage import EpisodeStorage
from sb3_gcslnf.common.samples import DistancePairs, EpisodeIndex


class DistancePairSampler(EpisodeStorage):
    """``sample_distance_pairs`` and ``sample_states`` on the buffer's finished episodes."""

    def sample_distance_pairs(self, batch_size: int, threshold: int, env: VecNormalize | None = None) -> DistancePairs:
        """Pairs for eq. 6-8 around anchors drawn uniformly over states of finished episodes.

        D+: j = round(j'), j' ~ triangle(i - n, i, i + n), clipped to [0, T];
        D-1: j uniform over {0..T} with |i - j| > n; D-2: a uniform state of a uniformly drawn other episode.
        """
        index = self.sample_transitions(batch_size)
        anchor = self._uniform_states(index)
        near = np.clip(np.rint(np.random.triangular(-threshold, 0.0, threshold, batch_size) + anchor), 0, index.length)
        far, has_far = far_states(anchor, index.length + 1, threshold)
        other = self._other_episodes(index)
        return self._to_samples(
            DistancePairs,
            self._goals(self.achieved_goals(index, anchor), env),
            self._goals(self.achieved_goals(index, near.astype(np.int64)), env),
            self._goals(self.achieved_goals(index, far), env),
            self._goals(self.achieved_goals(other, self._uniform_states(other)), env),
            has_far,
        )

    def _other_episodes(self, index: EpisodeIndex) -> EpisodeIndex:
        """For each row, the first transition of a finished episode other than the row's, uniform over episodes."""
        firsts = self.episode_firsts()
        if len(firsts) < 2:
            raise RuntimeError("pairs from different episodes need at least two finished episodes")
        own = np.searchsorted(firsts, index.start * self.n_envs + index.env)
        pick = np.random.randint(len(firsts) - 1, size=len(own))
        return self._index_of(firsts[pick + (pick >= own)])

    def sample_states(self, batch_size: int, env: VecNormalize | None = None) -> th.Tensor:
        """Achieved goals of states drawn as a uniform transition's episode, then a uniform state {0..T} of it."""
        index = self.sample_transitions(batch_size)
        return self.to_torch(self._goals(self.achieved_goals(index, self._uniform_states(index)), env), copy=False)


def far_states(anchor: np.ndarray, n_states: np.ndarray, threshold: int) -> tuple[np.ndarray, np.ndarray]:
    """A state j uniform over {0..n_states-1} with |anchor - j| > threshold, and whether one exists."""
    below = np.maximum(anchor - threshold, 0)  # states 0 .. anchor - threshold - 1
    above = np.maximum(n_states - anchor - threshold - 1, 0)  # states anchor + threshold + 1 ..
    choices = below + above
    pick = (np.random.rand(len(anchor)) * choices).astype(np.int64)
    far = np.where(pick < below, pick, anchor + threshold + 1 + pick - below)
    has_far = choices > 0
    return np.where(has_far, far, anchor), has_far
