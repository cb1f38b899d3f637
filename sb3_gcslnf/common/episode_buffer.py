"""A replay buffer that knows whole episodes, with the paper's samplers.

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

from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.common.vec_env import VecNormalize

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")
#: ``info`` key through which an algorithm hands the buffer log mu(a_t | s_t, g) of the action it took
BEHAVIOUR_LOG_PROB = "behaviour_log_prob"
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
    ``terminated`` is True only where the env terminated (a time limit is not a termination);
    ``behaviour_log_probs`` is log mu(a_t | s_t, g) of the policy that took the action, where the algorithm
    recorded it (HER A2C), else 0.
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
    behaviour_log_probs: th.Tensor


class StateTransitions(NamedTuple):
    """Achieved goals of s_t and s_{t+1}, of a uniform state of the same episode, and whether the env
    terminated at t + 1 (not by time limit), as tensors."""

    states: th.Tensor
    next_states: th.Tensor
    same_episode_states: th.Tensor
    terminated: th.Tensor


RewardFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


def check_future_discount(discount: Any) -> None:
    """A hindsight goal's offset discount is None (uniform offsets) or lies in (0, 1)."""
    is_number = isinstance(discount, (int, float)) and not isinstance(discount, bool)
    if discount is not None and not (is_number and 0.0 < discount < 1.0):
        raise ValueError(f"future_discount must be in (0, 1) or None, got {discount!r}")


class EpisodeReplayBuffer(DictReplayBuffer):
    """Dict replay buffer with episode bookkeeping per env column and vectorised samplers.

    Only finished episodes are sampled. Each sampler takes the env: given a ``VecNormalize``, it returns
    observations normalised as the policy sees them (the stored ones stay raw, as in SB3's buffers), and
    every goal (desired, relabelled achieved, final achieved) normalised with the ``desired_goal`` statistics,
    the scale of the policy's goal input; rewards are computed on raw goals, then normalised.

    :param buffer_size: total number of transitions kept (over all env columns), FIFO.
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
        return _normalised(observations, "observation", env), self.actions[index.position, index.env]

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
        return _normalised(goals, "desired_goal", env)

    def _to_samples(self, samples_class: type[Samples], *arrays: np.ndarray) -> Samples:
        """The typed batch, each numpy array converted to a tensor once (as SB3's ``to_torch``)."""
        return samples_class(*(self.to_torch(array, copy=False) for array in arrays))

    # ------------------------------------------------------------------ samplers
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

    def sample_distance_pairs(self, batch_size: int, threshold: int, env: VecNormalize | None = None) -> DistancePairs:
        """Pairs for eq. 6-8 around anchors drawn uniformly over states of finished episodes.

        D+: j = round(j'), j' ~ triangle(i - n, i, i + n), clipped to [0, T];
        D-1: j uniform over {0..T} with |i - j| > n; D-2: a uniform state of a uniformly drawn other episode.
        """
        index = self.sample_transitions(batch_size)
        anchor = self._uniform_states(index)
        near = np.clip(np.rint(np.random.triangular(-threshold, 0.0, threshold, batch_size) + anchor), 0, index.length)
        far, has_far = _far_states(anchor, index.length + 1, threshold)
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
            _normalised(next_observations, "observation", env),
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

    def sample_states(self, batch_size: int, env: VecNormalize | None = None) -> th.Tensor:
        """Achieved goals of states drawn as a uniform transition's episode, then a uniform state {0..T} of it."""
        index = self.sample_transitions(batch_size)
        return self.to_torch(self._goals(self.achieved_goals(index, self._uniform_states(index)), env), copy=False)


def _rows_mask(mask: np.ndarray, ndim: int) -> np.ndarray:
    """A per-row boolean mask shaped to broadcast over arrays of ``ndim`` dimensions."""
    return mask.reshape(-1, *([1] * (ndim - 1)))


def _normalised(array: np.ndarray, key: str, env: VecNormalize | None) -> np.ndarray:
    """``array`` normalised with the statistics of observation key ``key`` when ``env`` normalises that key."""
    if env is None or not env.norm_obs or key not in (env.norm_obs_keys or ()):
        return array
    return env._normalize_obs(array, env.obs_rms[key]).astype(np.float32)


def _far_states(anchor: np.ndarray, n_states: np.ndarray, threshold: int) -> tuple[np.ndarray, np.ndarray]:
    """A state j uniform over {0..n_states-1} with |anchor - j| > threshold, and whether one exists."""
    below = np.maximum(anchor - threshold, 0)  # states 0 .. anchor - threshold - 1
    above = np.maximum(n_states - anchor - threshold - 1, 0)  # states anchor + threshold + 1 ..
    choices = below + above
    pick = (np.random.rand(len(anchor)) * choices).astype(np.int64)
    far = np.where(pick < below, pick, anchor + threshold + 1 + pick - below)
    has_far = choices > 0
    return np.where(has_far, far, anchor), has_far
