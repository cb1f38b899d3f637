"""A replay buffer that knows whole episodes, with the samplers of the paper's eq. 1, 3 and 6-8.

Transitions are stored as in SB3's ``DictReplayBuffer``, one column per env. Each position also records the start
and length of its episode, once that episode has finished; an unfinished or overwritten episode has length 0 and is
never sampled. In an episode of T transitions, state k (0 <= k <= T) is the observation of transition k for k < T,
and the next observation of transition T - 1 for k = T: T transitions, T + 1 states and achieved goals.

A worked example, buffer_size 10, one env column, an episode of T = 4 written from position 8 (it wraps around)::

    position       8   9   0   1
    step t         0   1   2   3
    start          8   8   8   8      (recorded when the episode finishes)
    length         4   4   4   4
    state i: 0 = observations[8], 1 = next_observations[8], ..., 4 = next_observations[(8 + 3) % 10] = [1]

A sampled transition at position 0 has step t = (0 - 8) % 10 = 2; its hindsight goal (eq. 1) is the achieved goal
of a state i in {3, 4}, its original-goal tuple (eq. 3) has T - t = 2 and s_T = state 4.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.samples import DistancePairs, EpisodeIndex, HindsightSamples, OriginalGoalSamples

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")


class EpisodeReplayBuffer(DictReplayBuffer):
    """Dict replay buffer with episode bookkeeping per env column; only finished episodes are sampled.

    Each sampler takes the env: given a ``VecNormalize``, observations come normalised as the policy sees them (the
    stored ones stay raw, as in SB3) and every goal normalised with the ``desired_goal`` statistics.

    :param buffer_size: transitions kept over all env columns, FIFO.
    :param observation_space: the goal env's Dict observation space.
    :param action_space: its action space.
    :param device: where the sampled tensors go.
    :param n_envs: number of env columns.
    :param optimize_memory_usage: not supported (next observations are stored explicitly).
    :param handle_timeout_termination: keep time-limit truncations apart from terminations (True).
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
        if self.buffer_size >= 2**31:
            raise ValueError(f"buffer_size per env column must be below 2**31, got {self.buffer_size}")
        # (start, length) of each position's finished episode, side by side: one memory access per sampled row
        self.episode_bounds = np.zeros((self.buffer_size, self.n_envs, 2), dtype=np.int32)
        self._current_start, self._current_length = np.zeros((2, self.n_envs), dtype=np.int64)  # the running episodes
        self._n_episodes = self._n_finished_transitions = 0
        self.n_closed_episodes = 0  # finished episodes ever stored, overwritten ones included
        self._episode_firsts: set[int] = set()  # flat index (position * n_envs + env) of each finished episode's start
        self._firsts_cache: np.ndarray | None = None  # the same, sorted; rebuilt after an episode finishes or goes

    episode_start = property(lambda self: self.episode_bounds[..., 0], doc="(position, env): where its episode starts")
    episode_length = property(lambda self: self.episode_bounds[..., 1], doc="(position, env): its finished episode's T or 0")

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Buffers pickled before start and length shared one record load into it."""
        if "episode_start" in state:
            state["episode_bounds"] = np.stack([state.pop("episode_start"), state.pop("episode_length")], -1).astype(np.int32)
        self.__dict__.update(state)

    def add(  # type: ignore[override]  # Dict observations, as SB3's own DictReplayBuffer.add (same ignore there)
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
            raise ValueError(f"an episode is longer than the buffer holds per env column ({self.buffer_size} transitions); "
                             "raise buffer_size")  # fmt: skip
        self._forget_episodes_at(self.pos)
        super().add(obs, next_obs, action, reward, done, infos)
        self._current_length += 1
        for env in np.flatnonzero(done):
            self._close_episode(env)

    def _forget_episodes_at(self, position: int) -> None:
        """Before overwriting ``position``, make the whole finished episode there unsampleable."""
        for env in np.flatnonzero(self.episode_length[position] > 0):
            start, length = self.episode_start[position, env], self.episode_length[position, env]
            self.episode_length[(start + np.arange(length)) % self.buffer_size, env] = 0
            self._n_episodes -= 1
            self._n_finished_transitions -= int(length)
            self._episode_firsts.discard(int(start) * self.n_envs + int(env))
            self._firsts_cache = None

    def _close_episode(self, env: int | np.integer) -> None:
        start, length = self._current_start[env], self._current_length[env]
        self.episode_bounds[(start + np.arange(length)) % self.buffer_size, env] = (start, length)
        self._current_start[env], self._current_length[env] = self.pos, 0
        self._n_episodes += 1
        self._n_finished_transitions += int(length)
        self.n_closed_episodes += 1
        self._episode_firsts.add(int(start) * self.n_envs + env)
        self._firsts_cache = None

    @property
    def n_unfinished_episodes(self) -> int:
        """Episodes still running (not sampleable until they finish), at most one per env column."""
        return int(np.count_nonzero(self._current_length))

    def discard_unfinished_episodes(self) -> int:
        """Drop the running episodes (their env is about to be reset, or their end was never stored): they stay
        unsampleable and their slots are reused first. Returns how many transitions were dropped."""
        dropped = int(self._current_length.sum())
        self._current_start[:], self._current_length[:] = self.pos, 0
        return dropped

    def reset(self) -> None:
        super().reset()
        if hasattr(self, "episode_bounds"):  # SB3's __init__ calls reset before ours has run
            self.episode_length[:] = 0
            self._n_episodes = self._n_finished_transitions = 0
            self._episode_firsts.clear()
            self._firsts_cache = None
            self.discard_unfinished_episodes()

    @property
    def n_finished_episodes(self) -> int:
        """Finished episodes still in the buffer."""
        return self._n_episodes

    def episode_firsts(self) -> np.ndarray:
        """Flat indices (position * n_envs + env) of the first transition of every finished episode, ascending."""
        if self._firsts_cache is None:
            self._firsts_cache = np.array(sorted(self._episode_firsts), dtype=np.int64)
        return self._firsts_cache

    def sample_transitions(self, batch_size: int) -> EpisodeIndex:
        """Uniform transitions of finished episodes. Positions are drawn over the filled buffer and kept where a
        finished episode lies (no index to maintain, a cost that does not grow with the buffer); where finished
        transitions are rare (a buffer of mostly dropped episodes), they are listed once instead."""
        if self._n_episodes == 0:
            raise RuntimeError("the buffer holds no finished episode yet")
        filled = (self.buffer_size if self.full else self.pos) * self.n_envs
        lengths = self.episode_bounds.reshape(-1, 2)[:, 1]  # a view, flat index = position * n_envs + env
        accepted = np.empty(0, dtype=np.int64)
        while len(accepted) < batch_size:
            draws = int(1.2 * (batch_size - len(accepted)) * filled / self._n_finished_transitions) + 8
            if draws > filled:  # rarer than one in a few: list them
                finished = np.flatnonzero(lengths[:filled] > 0)
                return self.index_of(finished[np.random.randint(len(finished), size=batch_size)])
            candidates = np.random.randint(filled, size=draws)
            accepted = np.concatenate([accepted, candidates[lengths[candidates] > 0]])
        return self.index_of(accepted[:batch_size])

    def index_of(self, flat: np.ndarray) -> EpisodeIndex:
        """The episodes of flat indices (position * n_envs + env): with n_envs = 2, flat 7 is position 3, column 1."""
        position, env = np.divmod(flat, self.n_envs)
        start, length = self.episode_bounds.reshape(-1, 2)[flat].T.astype(np.int64)
        return EpisodeIndex(position, env, start, length, (position - start) % self.buffer_size)

    def achieved_goals(self, index: EpisodeIndex, state: np.ndarray) -> np.ndarray:
        """Achieved goal of state ``state`` (0 <= state <= T) of each sampled episode, raw."""
        return achieved_goals(self, index.start, index.env, np.asarray(state))

    def terminated(self, index: EpisodeIndex) -> np.ndarray:
        """Whether the env terminated after each sampled transition (a time limit is no termination)."""
        return (self.dones[index.position, index.env] * (1 - self.timeouts[index.position, index.env])).astype(bool)

    def observations_and_actions(self, index: EpisodeIndex, env: VecNormalize | None) -> tuple[np.ndarray, np.ndarray]:
        """The observation (normalised as the policy sees it) and the action of each sampled transition."""
        observations = normalised(self.observations["observation"][index.position, index.env], "observation", env)
        return observations, self.actions[index.position, index.env]

    # ------------------------------------------------------------------ the paper's samplers
    def sample_hindsight(
        self, batch_size: int, env: VecNormalize | None = None, future_discount: float | None = None
    ) -> HindsightSamples:
        """Eq. 1: the goal of (s_t, a_t) is the achieved goal of a later state i, t < i <= T: i - t uniform, or
        with ``future_discount`` d in (0, 1) truncated-geometric, P(i - t = k) proportional to d^(k - 1)."""
        index = self.sample_transitions(batch_size)
        future_state = future_states(index, future_discount)
        observations, actions = self.observations_and_actions(index, env)
        goals = normalised(self.achieved_goals(index, future_state), "desired_goal", env)
        return HindsightSamples(*(self.to_torch(array, copy=False) for array in (observations, actions, goals)))

    def sample_original(self, batch_size: int, env: VecNormalize | None = None) -> OriginalGoalSamples:
        """Eq. 3: (s_t, a_t) with the episode's own desired goal g, its final achieved goal s_T and T - t."""
        index = self.sample_transitions(batch_size)
        observations, actions = self.observations_and_actions(index, env)
        desired = normalised(self.observations["desired_goal"][index.position, index.env], "desired_goal", env)
        final = normalised(self.achieved_goals(index, index.length), "desired_goal", env)
        arrays = (observations, actions, desired, final, index.length - index.step)
        return OriginalGoalSamples(*(self.to_torch(array, copy=False) for array in arrays))

    def sample_distance_pairs(self, batch_size: int, threshold: int, env: VecNormalize | None = None) -> DistancePairs:
        """Eq. 6-8 around anchors uniform over the states of uniformly drawn finished transitions' episodes."""
        index = self.sample_transitions(batch_size)
        firsts = self.episode_firsts()
        return distance_pairs(self, index.start, index.length, index.env, firsts, self.episode_length, threshold, env)


def future_states(index: EpisodeIndex, discount: float | None = None) -> np.ndarray:
    """A state i, t < i <= T, of each sampled transition's episode: i - t uniform over {1..T-t}, or with ``discount``
    d truncated-geometric, P(i - t = k) proportional to d^(k-1) (inverting its distribution function)."""
    remaining, uniform = index.length - index.step, np.random.rand(len(index.position))
    if discount is None:
        return index.step + 1 + (uniform * remaining).astype(np.int64)
    offsets = np.floor(np.log1p(-uniform * (1 - discount**remaining)) / np.log(discount)).astype(np.int64)
    return index.step + 1 + np.minimum(offsets, remaining - 1)  # the min only guards float rounding


def uniform_states(length: np.ndarray) -> np.ndarray:
    """A state uniform over {0..T} of each episode of length T."""
    return (np.random.rand(len(length)) * (length + 1)).astype(np.int64)


def achieved_goals(buffer: DictReplayBuffer, start: np.ndarray, env: np.ndarray, state: np.ndarray) -> np.ndarray:
    """Achieved goal of state ``state`` of each episode (its start and env column) of a Dict buffer, raw. State i >= 1
    is the next observation of transition i - 1; the first state, only an observation, is gathered apart."""
    goals = buffer.next_observations["achieved_goal"][(start + np.maximum(state - 1, 0)) % buffer.buffer_size, env]
    first = np.flatnonzero(state == 0)
    if len(first):
        goals[first] = buffer.observations["achieved_goal"][start[first] % buffer.buffer_size, env[first]]
    return goals


def distance_pairs(
    buffer: DictReplayBuffer,
    start: np.ndarray,
    length: np.ndarray,
    env_column: np.ndarray,
    firsts: np.ndarray,
    lengths: np.ndarray,
    threshold: int,
    env: VecNormalize | None,
) -> DistancePairs:
    """Eq. 6-8 for anchors in the episodes (start, length, env column) of a Dict buffer (this one, or SB3's HER
    buffer): an anchor state i uniform over {0..T}; D+: j = round(j'), j' ~ triangle(i - n, i, i + n), clipped to
    [0, T]; D-1: j uniform with |i - j| > n; D-2: a uniform state of another finished episode, uniform over them.
    ``firsts``: the flat indices of every finished episode's first transition, ascending (at least two);
    ``lengths``: the episode length at each (position, env column)."""
    if len(firsts) < 2:
        raise RuntimeError("pairs from different episodes need at least two finished episodes")
    anchor = uniform_states(length)
    near = np.clip(np.rint(np.random.triangular(-threshold, 0.0, threshold, len(anchor)) + anchor), 0, length)
    far, has_far = far_states(anchor, length + 1, threshold)
    # another episode: skip the row's own among the sorted firsts, e.g. own = 2 of 4: pick 0, 1, 2 -> 0, 1, 3
    own = np.searchsorted(firsts, (start % buffer.buffer_size) * buffer.n_envs + env_column)
    pick = np.random.randint(len(firsts) - 1, size=len(own))
    other_start, other_column = np.divmod(firsts[pick + (pick >= own)], buffer.n_envs)
    other_state = uniform_states(lengths[other_start, other_column].astype(np.int64))

    def goals(*where: np.ndarray) -> th.Tensor:
        return buffer.to_torch(normalised(achieved_goals(buffer, *where), "desired_goal", env), copy=False).flatten(1)

    return DistancePairs(
        goals(start, env_column, anchor),
        goals(start, env_column, near.astype(np.int64)),
        goals(start, env_column, far),
        goals(other_start, other_column, other_state),
        buffer.to_torch(has_far, copy=False),
    )


def far_states(anchor: np.ndarray, n_states: np.ndarray, threshold: int) -> tuple[np.ndarray, np.ndarray]:
    """A state j uniform over {0..n_states-1} with |anchor - j| > threshold, and whether one exists. With 11 states,
    anchor 3 and n = 5: j in {9, 10} (none below), pick 0 -> 9, pick 1 -> 10."""
    below = np.maximum(anchor - threshold, 0)  # states 0 .. anchor - threshold - 1
    above = np.maximum(n_states - anchor - threshold - 1, 0)  # states anchor + threshold + 1 ..
    choices = below + above
    pick = (np.random.rand(len(anchor)) * choices).astype(np.int64)
    far = np.where(pick < below, pick, anchor + threshold + 1 + pick - below)
    has_far = choices > 0
    return np.where(has_far, far, anchor), has_far


def normalised(array: np.ndarray, key: str, env: VecNormalize | None) -> np.ndarray:
    """``array`` normalised with the statistics of observation key ``key`` when ``env`` normalises that key."""
    if env is None or not env.norm_obs or key not in (env.norm_obs_keys or ()):
        return array
    return env._normalize_obs(array, env.obs_rms[key]).astype(np.float32)
