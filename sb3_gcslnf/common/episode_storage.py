"""Storage and episode bookkeeping of the episode buffer: SB3's ``DictReplayBuffer`` storage, with the start and
length of each position's finished episode, and uniform transitions of finished episodes to build samplers on.

Transitions are stored as in SB3's ``DictReplayBuffer`` (one column per env).
On top of that every position carries the start and the length of the episode
it belongs to, side by side in one int32 record so that a sampled position costs
one memory access for both; they are set only once that episode has finished, and
an unfinished or overwritten episode has length 0 and is never sampled.

Inside an episode of length T, state k (0 <= k <= T) is the observation at
transition k for k < T and the last next-observation for k = T, so an episode
holds T transitions and T + 1 achieved goals.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.samples import EpisodeIndex, Samples

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")
#: ``info`` key through which an algorithm hands the buffer log mu(a_t | s_t, g) of the action it took
BEHAVIOUR_LOG_PROB = "behaviour_log_prob"


class EpisodeStorage(DictReplayBuffer):
    """Dict replay buffer with episode bookkeeping per env column; ``sample_transitions`` draws uniform
    transitions of finished episodes, on which the samplers (``sb3_gcslnf.common.samplers``) build their batches.
    The parameters are ``EpisodeReplayBuffer``'s.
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
        self.episode_bounds = np.zeros((self.buffer_size, self.n_envs, 2), dtype=np.int32)  # (start, length)
        self.behaviour_log_probs = np.zeros((self.buffer_size, self.n_envs), dtype=np.float32)
        self._current_start = np.zeros(self.n_envs, dtype=np.int64)
        self._current_length = np.zeros(self.n_envs, dtype=np.int64)
        self._n_episodes = 0
        self._n_finished_transitions = 0
        self.n_closed_episodes = 0  # finished episodes ever stored, overwritten ones included
        self._episode_firsts: set[int] = set()  # flat index (position * n_envs + env) of each finished episode's start
        self._firsts_cache: np.ndarray | None = None  # the same, sorted; rebuilt after an episode finishes or goes

    @property
    def episode_start(self) -> np.ndarray:
        """Start position of the finished episode at each (position, env), a writable view."""
        return self.episode_bounds[..., 0]

    @property
    def episode_length(self) -> np.ndarray:
        """Length of the finished episode at each (position, env), 0 where none is, a writable view."""
        return self.episode_bounds[..., 1]

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Buffers pickled before start and length shared one record load into it."""
        if "episode_start" in state:
            state["episode_bounds"] = np.stack([state.pop("episode_start"), state.pop("episode_length")], -1).astype(np.int32)
        self.__dict__.update(state)

    # ------------------------------------------------------------------ storage
    def add(  # type: ignore[override]  # dict observations, as SB3's own DictReplayBuffer.add (same ignore there)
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
        self.behaviour_log_probs[self.pos] = [info.get(BEHAVIOUR_LOG_PROB, 0.0) for info in infos]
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
        positions = (start + np.arange(length)) % self.buffer_size
        self.episode_start[positions, env] = start
        self.episode_length[positions, env] = length
        self._current_start[env] = self.pos
        self._current_length[env] = 0
        self._n_episodes += 1
        self._n_finished_transitions += int(length)
        self.n_closed_episodes += 1
        self._episode_firsts.add(int(start) * self.n_envs + env)
        self._firsts_cache = None

    @property
    def n_unfinished_episodes(self) -> int:
        """Episodes still running (not sampleable until they finish), at most one per env column."""
        return int(np.count_nonzero(self._current_length))

    @property
    def n_unfinished_transitions(self) -> int:
        """Transitions of the episodes still running."""
        return int(self._current_length.sum())

    def discard_unfinished_episodes(self) -> int:
        """Drop the running episodes (their env is about to be reset, or their end was never stored): they stay
        unsampleable and their slots are reused first. Returns how many transitions were dropped."""
        dropped = self.n_unfinished_transitions
        self._current_start[:] = self.pos
        self._current_length[:] = 0
        return dropped

    def reset(self) -> None:
        super().reset()
        if hasattr(self, "episode_bounds"):
            self.episode_length[:] = 0
            self._n_episodes = self._n_finished_transitions = 0
            self._episode_firsts.clear()
            self._firsts_cache = None
            self.discard_unfinished_episodes()

    # ------------------------------------------------------------------ episodes
    def episode_firsts(self) -> np.ndarray:
        """Flat indices (position * n_envs + env) of the first transition of every finished episode, ascending."""
        if self._firsts_cache is None:
            self._firsts_cache = np.array(sorted(self._episode_firsts), dtype=np.int64)
        return self._firsts_cache

    @property
    def n_finished_transitions(self) -> int:
        return self._n_finished_transitions

    @property
    def n_finished_episodes(self) -> int:
        """Number of finished episodes still in the buffer."""
        return self._n_episodes

    def sample_transitions(self, batch_size: int) -> EpisodeIndex:
        """Uniform transitions of finished episodes, with their episode's start, length and step t.

        Positions are drawn uniformly over the filled buffer and kept where a finished episode lies: no index
        of transitions to maintain, and a cost that does not grow with the buffer. Where finished transitions
        are too rare for that (a buffer of mostly dropped episodes), they are listed once instead.
        """
        if self._n_episodes == 0:
            raise RuntimeError("the buffer holds no finished episode yet")
        filled = (self.buffer_size if self.full else self.pos) * self.n_envs
        lengths = self.episode_bounds.reshape(-1, 2)[:, 1]  # a view, flat index = position * n_envs + env
        accepted = np.empty(0, dtype=np.int64)
        while len(accepted) < batch_size:
            draws = int(1.2 * (batch_size - len(accepted)) * filled / self._n_finished_transitions) + 8
            if draws > filled:  # rarer than one in a few: list them
                finished = np.flatnonzero(lengths[:filled] > 0)
                return self._index_of(finished[np.random.randint(len(finished), size=batch_size)])
            candidates = np.random.randint(filled, size=draws)
            accepted = np.concatenate([accepted, candidates[lengths[candidates] > 0]])
        return self._index_of(accepted[:batch_size])

    def _index_of(self, flat: np.ndarray) -> EpisodeIndex:
        position, env = np.divmod(flat, self.n_envs)
        start, length = self.episode_bounds.reshape(-1, 2)[flat].T.astype(np.int64)
        return EpisodeIndex(position, env, start, length, (position - start) % self.buffer_size)

    def _at_step(self, index: EpisodeIndex, step: np.ndarray) -> np.ndarray:
        """Buffer position of step ``step`` (0 <= step < T) of each sampled episode."""
        return (index.start + step) % self.buffer_size

    def achieved_goals(self, index: EpisodeIndex, state: np.ndarray) -> np.ndarray:
        """Achieved goal of state ``state`` (0 <= state <= T) of each sampled episode, raw; goals of any shape."""
        state = np.asarray(state)
        goals = self.next_observations["achieved_goal"][self._at_step(index, np.maximum(state - 1, 0)), index.env]
        first = np.flatnonzero(state == 0)  # the episode's first state is only an observation: gather those few apart
        if len(first):
            goals[first] = self.observations["achieved_goal"][index.start[first] % self.buffer_size, index.env[first]]
        return goals

    def _observation_and_action(self, index: EpisodeIndex, env: VecNormalize | None) -> tuple[np.ndarray, np.ndarray]:
        observations = self.observations["observation"][index.position, index.env]
        return normalised(observations, "observation", env), self.actions[index.position, index.env]

    def _uniform_states(self, index: EpisodeIndex) -> np.ndarray:
        """A state uniform over {0..T} of each sampled episode."""
        return (np.random.rand(len(index.position)) * (index.length + 1)).astype(np.int64)

    def _future_states(self, index: EpisodeIndex, discount: float | None = None) -> np.ndarray:
        """A state i > t of each sampled transition's episode: uniform over {t+1..T}, or with ``discount`` d,
        i - t geometric, P(i - t = k) proportional to d^(k-1) for k in {1..T-t} (the truncated geometric)."""
        remaining, uniform = index.length - index.step, np.random.rand(len(index.position))
        if discount is None:
            return index.step + 1 + (uniform * remaining).astype(np.int64)
        offsets = np.floor(np.log1p(-uniform * (1 - discount**remaining)) / np.log(discount)).astype(np.int64)
        return index.step + 1 + np.minimum(offsets, remaining - 1)  # the min only guards float rounding

    def _terminated(self, index: EpisodeIndex) -> np.ndarray:
        """Whether the env terminated after each sampled transition (a time limit is no termination)."""
        return (self.dones[index.position, index.env] * (1 - self.timeouts[index.position, index.env])).astype(bool)

    def _goals(self, goals: np.ndarray, env: VecNormalize | None) -> np.ndarray:
        """Goals as the networks see them: normalised like the desired goal when ``env`` normalises it."""
        return normalised(goals, "desired_goal", env)

    def _to_samples(self, samples_class: type[Samples], *arrays: np.ndarray) -> Samples:
        """The typed batch, each numpy array converted to a tensor once (as SB3's ``to_torch``)."""
        return samples_class(*(self.to_torch(array, copy=False) for array in arrays))


def normalised(array: np.ndarray, key: str, env: VecNormalize | None) -> np.ndarray:
    """``array`` normalised with the statistics of observation key ``key`` when ``env`` normalises that key."""
    if env is None or not env.norm_obs or key not in (env.norm_obs_keys or ()):
        return array
    return env._normalize_obs(array, env.obs_rms[key]).astype(np.float32)
