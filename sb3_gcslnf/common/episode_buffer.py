"""A replay buffer that knows whole episodes, with the paper's samplers.

Transitions are stored as in SB3's ``DictReplayBuffer`` (one column per env).
On top of that every position carries the start and the length of the episode
it belongs to, set only once that episode has finished; an unfinished or an
overwritten episode has length 0 and is never sampled.

Inside an episode of length T, state k (0 <= k <= T) is the observation at
transition k for k < T and the last next-observation for k = T, so an episode
holds T transitions and T + 1 achieved goals.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import DictReplayBuffer

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")
Samples = TypeVar("Samples", bound=tuple)


class EpisodeIndex(NamedTuple):
    """Where sampled transitions live: buffer position, env column, episode start, length and step t."""

    position: np.ndarray
    env: np.ndarray
    start: np.ndarray
    length: np.ndarray
    step: np.ndarray


class HindsightSamples(NamedTuple):
    """(s_t, a_t, g' = achieved goal at t + i), i > 0 (paper eq. 1), as tensors: (batch, ...) each."""

    observations: th.Tensor
    actions: th.Tensor
    goals: th.Tensor


class OriginalGoalSamples(NamedTuple):
    """(s_t, a_t, s_T, g) with the original desired goal g (paper eq. 3) and T - t, as tensors."""

    observations: th.Tensor
    actions: th.Tensor
    desired_goals: th.Tensor
    final_achieved_goals: th.Tensor
    steps_to_end: th.Tensor  # T - t, (batch,)


class DistancePairs(NamedTuple):
    """Goal pairs for a learned distance, as tensors: each anchor s_i with a D+ partner (eq. 6), a
    same-episode partner more than n steps away (D-1, eq. 7) and a partner from another episode (D-2, eq. 8).
    ``has_far_partner`` is False where the episode is too short for a D-1 partner; those rows carry the
    anchor itself and must be masked.
    """

    anchors: th.Tensor
    near: th.Tensor
    far: th.Tensor
    other_episode: th.Tensor
    has_far_partner: th.Tensor


class GoalTransitions(NamedTuple):
    """TD transitions (s_t, a_t, r_t, s_{t+1}, g) for goal-conditioned value learning, as tensors.

    Relabelled rows take as goal the achieved goal of a state i, t < i <= T, of the same episode
    (``goal_offsets`` = i - t); the other rows keep the original desired goal (``goal_offsets`` = 0).
    ``next_achieved_goals`` is the achieved goal of s_{t+1}, the input of the reward function;
    ``terminated`` is True only where the env terminated (a time limit is not a termination).
    """

    observations: th.Tensor
    actions: th.Tensor
    next_observations: th.Tensor
    goals: th.Tensor
    next_achieved_goals: th.Tensor
    rewards: th.Tensor
    goal_offsets: th.Tensor
    relabelled: th.Tensor
    terminated: th.Tensor


class StateTransitions(NamedTuple):
    """Achieved goals of s_t and s_{t+1}, of a uniform state of the same episode, and whether the env
    terminated at t + 1 (not by time limit), as tensors."""

    states: th.Tensor
    next_states: th.Tensor
    same_episode_states: th.Tensor
    terminated: th.Tensor


RewardFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


class EpisodeReplayBuffer(DictReplayBuffer):
    """Dict replay buffer with episode bookkeeping per env column and vectorised samplers.

    :param buffer_size: total number of transitions kept (over all env columns), FIFO.
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        device: th.device | str = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
    ):
        if optimize_memory_usage:
            raise ValueError("EpisodeReplayBuffer stores next observations explicitly; optimize_memory_usage is not supported")
        super().__init__(buffer_size, observation_space, action_space, device, n_envs, False, handle_timeout_termination)
        self.episode_start = np.zeros((self.buffer_size, self.n_envs), dtype=np.int64)
        self.episode_length = np.zeros((self.buffer_size, self.n_envs), dtype=np.int64)
        self._current_start = np.zeros(self.n_envs, dtype=np.int64)
        self._current_length = np.zeros(self.n_envs, dtype=np.int64)
        self._n_episodes = 0
        self._version = 0
        self._finished_cache: tuple[int, np.ndarray] | None = None

    # ------------------------------------------------------------------ storage
    def add(
        self,
        obs: dict[str, np.ndarray],
        next_obs: dict[str, np.ndarray],
        action: np.ndarray,
        reward: np.ndarray,
        done: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        for name, batch in (("observation", obs), ("next observation", next_obs)):
            for key, value in batch.items():
                if not np.all(np.isfinite(value)):
                    raise ValueError(f"{name} key {key!r} contains NaN or inf: {value!r}")
        if np.any(self._current_length >= self.buffer_size):
            raise ValueError(
                f"an episode is longer than the buffer holds per env column ({self.buffer_size} transitions); "
                "raise buffer_size"
            )
        self._forget_episodes_at(self.pos)
        super().add(obs, next_obs, action, reward, done, infos)
        self._current_length += 1
        for env in np.flatnonzero(done):
            self._close_episode(env)
        self._version += 1

    def _forget_episodes_at(self, position: int) -> None:
        """Before overwriting ``position``, make the whole finished episode there unsampleable."""
        for env in np.flatnonzero(self.episode_length[position] > 0):
            start, length = self.episode_start[position, env], self.episode_length[position, env]
            self.episode_length[(start + np.arange(length)) % self.buffer_size, env] = 0
            self._n_episodes -= 1

    def _close_episode(self, env: int) -> None:
        start, length = self._current_start[env], self._current_length[env]
        positions = (start + np.arange(length)) % self.buffer_size
        self.episode_start[positions, env] = start
        self.episode_length[positions, env] = length
        self._current_start[env] = self.pos
        self._current_length[env] = 0
        self._n_episodes += 1

    def discard_unfinished_episodes(self) -> None:
        """Drop the running episodes (their env is about to be reset): they stay unsampleable."""
        self._current_start[:] = self.pos
        self._current_length[:] = 0

    def reset(self) -> None:
        super().reset()
        if hasattr(self, "episode_length"):
            self.episode_length[:] = 0
            self._n_episodes = 0
            self.discard_unfinished_episodes()
            self._version += 1

    # ------------------------------------------------------------------ episodes
    def _finished_flat_indices(self) -> np.ndarray:
        """Flat (position * n_envs + env) indices of all transitions of finished episodes."""
        if self._finished_cache is None or self._finished_cache[0] != self._version:
            filled = self.buffer_size if self.full else self.pos
            self._finished_cache = (self._version, np.flatnonzero(self.episode_length[:filled].ravel() > 0))
        return self._finished_cache[1]

    @property
    def n_finished_transitions(self) -> int:
        return len(self._finished_flat_indices())

    @property
    def n_finished_episodes(self) -> int:
        """Number of finished episodes still in the buffer."""
        return self._n_episodes

    def sample_transitions(self, batch_size: int) -> EpisodeIndex:
        """Uniform transitions of finished episodes, with their episode's start, length and step t."""
        flat = self._finished_flat_indices()
        if len(flat) == 0:
            raise RuntimeError("the buffer holds no finished episode yet")
        return self._index_of(flat[np.random.randint(len(flat), size=batch_size)])

    def _index_of(self, flat: np.ndarray) -> EpisodeIndex:
        position, env = np.divmod(flat, self.n_envs)
        start, length = self.episode_start[position, env], self.episode_length[position, env]
        return EpisodeIndex(position, env, start, length, (position - start) % self.buffer_size)

    def _at_step(self, index: EpisodeIndex, step: np.ndarray) -> np.ndarray:
        """Buffer position of step ``step`` (0 <= step < T) of each sampled episode."""
        return (index.start + step) % self.buffer_size

    def achieved_goals(self, index: EpisodeIndex, state: np.ndarray) -> np.ndarray:
        """Achieved goal of state ``state`` (0 <= state <= T) of each sampled episode."""
        state = np.asarray(state)
        after = self.next_observations["achieved_goal"][self._at_step(index, np.maximum(state - 1, 0)), index.env]
        before = self.observations["achieved_goal"][index.start % self.buffer_size, index.env]
        return np.where((state == 0)[:, None], before, after)

    def _observation_and_action(self, index: EpisodeIndex) -> tuple[np.ndarray, np.ndarray]:
        return (
            self.observations["observation"][index.position, index.env],
            self.actions[index.position, index.env],
        )

    def _uniform_states(self, index: EpisodeIndex) -> np.ndarray:
        """A state uniform over {0..T} of each sampled episode."""
        return (np.random.rand(len(index.position)) * (index.length + 1)).astype(np.int64)

    def _future_states(self, index: EpisodeIndex) -> np.ndarray:
        """A state i uniform over {t+1..T} of each sampled transition's episode."""
        return index.step + 1 + (np.random.rand(len(index.position)) * (index.length - index.step)).astype(np.int64)

    def _terminated(self, index: EpisodeIndex) -> np.ndarray:
        """Whether the env terminated after each sampled transition (a time limit is no termination)."""
        return (self.dones[index.position, index.env] * (1 - self.timeouts[index.position, index.env])).astype(bool)

    def _to_samples(self, samples_class: type[Samples], *arrays: np.ndarray) -> Samples:
        """The typed batch, each numpy array converted to a tensor once (as SB3's ``to_torch``)."""
        return samples_class(*(self.to_torch(array, copy=False) for array in arrays))

    # ------------------------------------------------------------------ samplers
    def sample_hindsight(self, batch_size: int) -> HindsightSamples:
        """Hindsight tuples of eq. 1: the goal is a strictly later achieved goal, i ~ U{1..T-t}."""
        index = self.sample_transitions(batch_size)
        future_state = self._future_states(index)
        observations, actions = self._observation_and_action(index)
        return self._to_samples(HindsightSamples, observations, actions, self.achieved_goals(index, future_state))

    def sample_original(self, batch_size: int) -> OriginalGoalSamples:
        """Original-goal tuples of eq. 3 with the episode's final achieved goal and T - t."""
        index = self.sample_transitions(batch_size)
        observations, actions = self._observation_and_action(index)
        return self._to_samples(
            OriginalGoalSamples,
            observations,
            actions,
            self.observations["desired_goal"][index.position, index.env],
            self.achieved_goals(index, index.length),
            index.length - index.step,
        )

    def sample_distance_pairs(self, batch_size: int, threshold: int) -> DistancePairs:
        """Pairs for eq. 6-8 around anchors drawn uniformly over states of finished episodes.

        D+: j = round(j'), j' ~ triangle(i - n, i, i + n), clipped to [0, T];
        D-1: j uniform over {0..T} with |i - j| > n; D-2: a state of another episode.
        """
        index = self.sample_transitions(batch_size)
        anchor = self._uniform_states(index)
        near = np.clip(np.rint(np.random.triangular(-threshold, 0.0, threshold, batch_size) + anchor), 0, index.length)
        far, has_far = _far_states(anchor, index.length + 1, threshold)
        other = self._sample_other_episode_states(index)
        return self._to_samples(
            DistancePairs,
            self.achieved_goals(index, anchor),
            self.achieved_goals(index, near.astype(np.int64)),
            self.achieved_goals(index, far),
            other,
            has_far,
        )

    def _sample_other_episode_states(self, index: EpisodeIndex) -> np.ndarray:
        """Achieved goal of a uniform state of another finished episode than each row's (rejection sampling)."""
        flat = self._finished_flat_indices()
        picks = flat[np.random.randint(len(flat), size=len(index.position))]
        for attempt in range(1, 10_000):
            position, env = np.divmod(picks, self.n_envs)
            same = (env == index.env) & (self.episode_start[position, env] == index.start)
            if not same.any():
                break
            if attempt == 64 and self.n_finished_episodes < 2:
                raise RuntimeError("pairs from different episodes need at least two finished episodes")
            picks[same] = flat[np.random.randint(len(flat), size=int(same.sum()))]
        else:
            raise RuntimeError("could not draw states of other episodes: one episode fills nearly all of the buffer")
        other = self._index_of(picks)
        return self.achieved_goals(other, self._uniform_states(other))

    def sample_goal_transitions(
        self, batch_size: int, relabel_fraction: float, reward_function: RewardFunction
    ) -> GoalTransitions:
        """Transitions of finished episodes; each row is relabelled with probability ``relabel_fraction``
        with a future achieved goal, state i ~ U{t+1..T} (HER's "future" strategy), else keeps its desired goal.
        ``reward_function(next achieved goals, goals)`` gives the rewards, one batched call on numpy arrays."""
        index = self.sample_transitions(batch_size)
        relabelled = np.random.rand(batch_size) < relabel_fraction
        future_state = self._future_states(index)
        observations, actions = self._observation_and_action(index)
        desired = self.observations["desired_goal"][index.position, index.env]
        goals = np.where(relabelled[:, None], self.achieved_goals(index, future_state), desired)
        next_achieved_goals = self.next_observations["achieved_goal"][index.position, index.env]
        return self._to_samples(
            GoalTransitions,
            observations,
            actions,
            self.next_observations["observation"][index.position, index.env],
            goals,
            next_achieved_goals,
            np.asarray(reward_function(next_achieved_goals, goals), dtype=np.float32),
            np.where(relabelled, future_state - index.step, 0),
            relabelled,
            self._terminated(index),
        )

    def sample_state_transitions(self, batch_size: int) -> StateTransitions:
        """Achieved goals of (s_t, s_{t+1}) of uniform transitions, of a uniform state of the same episode,
        and whether the env terminated at t + 1."""
        index = self.sample_transitions(batch_size)
        return self._to_samples(
            StateTransitions,
            self.achieved_goals(index, index.step),
            self.achieved_goals(index, index.step + 1),
            self.achieved_goals(index, self._uniform_states(index)),
            self._terminated(index),
        )

    def sample_states(self, batch_size: int) -> th.Tensor:
        """Achieved goals of states drawn as a uniform transition's episode, then a uniform state {0..T} of it."""
        index = self.sample_transitions(batch_size)
        return self.to_torch(self.achieved_goals(index, self._uniform_states(index)), copy=False)


def _far_states(anchor: np.ndarray, n_states: np.ndarray, threshold: int) -> tuple[np.ndarray, np.ndarray]:
    """A state j uniform over {0..n_states-1} with |anchor - j| > threshold, and whether one exists."""
    below = np.maximum(anchor - threshold, 0)  # states 0 .. anchor - threshold - 1
    above = np.maximum(n_states - anchor - threshold - 1, 0)  # states anchor + threshold + 1 ..
    choices = below + above
    pick = (np.random.rand(len(anchor)) * choices).astype(np.int64)
    far = np.where(pick < below, pick, anchor + threshold + 1 + pick - below)
    has_far = choices > 0
    return np.where(has_far, far, anchor), has_far
