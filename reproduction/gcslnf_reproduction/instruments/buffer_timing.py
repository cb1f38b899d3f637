"""What the speed benchmark times on the episode buffer: one GCSL-NF step's sampler calls, the floor of their memory
reads, SB3's own sampler on the same storage, and calls timed in turns on a shared machine."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.buffers import DictReplayBuffer

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer


def interleaved_milliseconds(calls: dict[Any, Callable[[], None]], repeats: int, rounds: int = 7) -> dict[Any, float]:
    """Milliseconds per call of each, timed in turns (``rounds`` rounds of ``repeats`` calls of each) so that
    the drift of a shared machine hits all alike: the median over rounds."""
    for call in calls.values():
        call()
    times: dict[Any, list[float]] = {name: [] for name in calls}
    for _ in range(rounds):
        for name, call in calls.items():
            started = time.perf_counter()
            for _ in range(repeats):
                call()
            times[name].append(1000 * (time.perf_counter() - started) / repeats)
    return {name: float(np.median(values)) for name, values in times.items()}


def filled_buffer(transitions: int, columns: int = 100) -> EpisodeReplayBuffer:
    """A point-mass-shaped buffer holding ``transitions`` transitions in episodes of 50."""
    space = gym.make("sb3_gcslnf/PointMass-v0").observation_space
    assert isinstance(space, gym.spaces.Dict)
    buffer = EpisodeReplayBuffer(transitions, space, gym.spaces.Discrete(5), device="cpu", n_envs=columns)
    rng = np.random.default_rng(0)
    for step in range(transitions // columns):
        obs = {key: rng.uniform(-1, 1, (columns, 2)).astype(np.float32) for key in space.spaces}
        done = np.full(columns, step % 50 == 49)
        buffer.add(obs, obs, rng.integers(0, 5, (columns, 1)), np.zeros(columns), done, [{}] * columns)
    return buffer


HINDSIGHT_ROWS, ORIGINAL_ROWS, ANCHORS, THRESHOLD = 128, 128, 85, 5  # one GCSL-NF step's batches at its defaults


def sampler_calls(buffer: EpisodeReplayBuffer) -> Callable[[], None]:
    """One GCSL-NF step's sampler calls: hindsight and original-goal tuples, and distance anchors."""

    def calls() -> None:
        buffer.sample_hindsight(HINDSIGHT_ROWS)
        buffer.sample_original(ORIGINAL_ROWS)
        buffer.sample_distance_pairs(ANCHORS, THRESHOLD)

    return calls


def gather_floor(buffer: EpisodeReplayBuffer) -> Callable[[], None]:
    """The memory reads of ``sampler_calls`` and nothing else: as many random row gathers from the same arrays
    as the samplers make, counted from their code. Per hindsight row: its episode record, observation, action
    and a future achieved goal; per original-goal row the same and its desired goal; per anchor: its episode
    record, three achieved goals of its episode, another episode's record and one of its achieved goals."""
    bounds, observations, actions, achieved, desired = (
        array.reshape(buffer.buffer_size * buffer.n_envs, -1)
        for array in (buffer.episode_bounds, buffer.observations["observation"], buffer.actions,
                      buffer.next_observations["achieved_goal"], buffer.observations["desired_goal"])
    )  # fmt: skip
    reads = [
        *((array, HINDSIGHT_ROWS) for array in (bounds, observations, actions, achieved)),
        *((array, ORIGINAL_ROWS) for array in (bounds, observations, actions, achieved, desired)),
        *((array, ANCHORS) for array in (bounds, achieved, achieved, achieved, bounds, achieved)),
    ]

    def calls() -> None:
        for array, rows in reads:
            array[np.random.randint(len(array), size=rows)]

    return calls


def sb3_sampler_call(buffer: EpisodeReplayBuffer) -> Callable[[], None]:
    """SB3's own uniform ``DictReplayBuffer.sample`` of 256 transitions from the same storage, for reference."""

    def call() -> None:
        DictReplayBuffer.sample(buffer, 256)

    return call


def bytes_per_transition(buffer: EpisodeReplayBuffer) -> float:
    arrays = [*buffer.observations.values(), *buffer.next_observations.values(), buffer.actions, buffer.rewards,
              buffer.dones, buffer.timeouts, buffer.episode_bounds]  # fmt: skip
    return sum(array.nbytes for array in arrays) / (buffer.buffer_size * buffer.n_envs)
