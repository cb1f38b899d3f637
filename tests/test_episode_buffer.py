"""Property tests of the episode buffer's samplers on tagged episodes.

Every stored value carries (episode id, state index): observation and achieved goal of
state k are (ep, k), the desired goal is (ep, -1), the action taken at step t is t. A
sampled value therefore says which episode and which step it came from.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer

TAG_BOX = spaces.Box(-1e6, 1e6, shape=(2,), dtype=np.float32)
OBSERVATION_SPACE = spaces.Dict({"observation": TAG_BOX, "achieved_goal": TAG_BOX, "desired_goal": TAG_BOX})
ACTION_SPACE = spaces.Box(-1e6, 1e6, shape=(1,), dtype=np.float32)


class TaggedFill:
    """Fills a buffer column-wise with episodes of given lengths and remembers which ones are sampleable."""

    def __init__(self, buffer: EpisodeReplayBuffer, lengths_per_env: list[list[int]]):
        self.buffer = buffer
        self.lengths = lengths_per_env
        self.next_id = 0
        self.current = [self._new_episode(env) for env in range(buffer.n_envs)]
        self.finished: dict[int, tuple[int, int]] = {}  # id -> (first add index, length)
        self.adds = 0

    def _new_episode(self, env: int) -> dict:
        lengths = self.lengths[env]
        episode = {"id": self.next_id, "t": 0, "length": lengths[self.next_id % len(lengths)], "first_add": None}
        self.next_id += 1
        return episode

    def add(self, steps: int) -> None:
        n_envs = self.buffer.n_envs
        for _ in range(steps):
            obs = {key: np.zeros((n_envs, 2), np.float32) for key in OBSERVATION_SPACE.spaces}
            next_obs = {key: np.zeros((n_envs, 2), np.float32) for key in OBSERVATION_SPACE.spaces}
            actions = np.zeros((n_envs, 1), np.float32)
            dones = np.zeros(n_envs, dtype=bool)
            for env, episode in enumerate(self.current):
                ep, t = episode["id"], episode["t"]
                if episode["first_add"] is None:
                    episode["first_add"] = self.adds
                obs["observation"][env] = obs["achieved_goal"][env] = (ep, t)
                next_obs["observation"][env] = next_obs["achieved_goal"][env] = (ep, t + 1)
                obs["desired_goal"][env] = next_obs["desired_goal"][env] = (ep, -1)
                actions[env] = t
                dones[env] = t + 1 == episode["length"]
            self.buffer.add(obs, next_obs, actions, np.zeros(n_envs), dones, [{} for _ in range(n_envs)])
            for env, episode in enumerate(self.current):
                if dones[env]:
                    self.finished[episode["id"]] = (episode["first_add"], episode["length"])
                    self.current[env] = self._new_episode(env)
                else:
                    episode["t"] += 1
            self.adds += 1

    def sampleable(self) -> dict[int, int]:
        """Finished episodes whose first transition has not been overwritten: id -> length T."""
        oldest_kept = self.adds - self.buffer.buffer_size
        return {ep: length for ep, (first, length) in self.finished.items() if first >= oldest_kept}


def as_numpy(samples):
    """A sampler's typed batch of tensors as the same NamedTuple of numpy arrays."""
    return type(samples)(*(None if field is None else field.numpy() for field in samples))


def _ids_and_steps(values) -> tuple[np.ndarray, np.ndarray]:
    values = np.asarray(values)
    return values[:, 0].astype(int), values[:, 1].astype(int)


buffer_cases = st.integers(1, 3).flatmap(
    lambda n_envs: st.tuples(
        st.just(n_envs),
        st.integers(12, 40),  # transitions per env column
        st.lists(st.lists(st.integers(1, 12), min_size=1, max_size=4), min_size=n_envs, max_size=n_envs),
        st.integers(1, 120),  # adds
        st.integers(1, 4),  # threshold n
        st.integers(0, 2**31 - 1),  # numpy seed
    )
)
property_settings = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _filled(case, buffer_class: type[EpisodeReplayBuffer] = EpisodeReplayBuffer) -> tuple[TaggedFill, int, dict[int, int]]:
    n_envs, per_env, lengths, adds, threshold, seed = case
    buffer = buffer_class(per_env * n_envs, OBSERVATION_SPACE, ACTION_SPACE, device="cpu", n_envs=n_envs)
    fill = TaggedFill(buffer, lengths)
    fill.add(adds)
    np.random.seed(seed)
    return fill, threshold, fill.sampleable()


@property_settings
@given(buffer_cases)
def test_finished_episode_count_matches_the_simulation(case):
    fill, _, sampleable = _filled(case)
    assert fill.buffer.n_finished_episodes == len(sampleable)


@property_settings
@given(buffer_cases)
def test_hindsight_goal_is_a_strictly_later_achieved_goal_of_the_same_episode(case):
    fill, _, sampleable = _filled(case)
    if not sampleable:
        with pytest.raises(RuntimeError, match="no finished episode"):
            fill.buffer.sample_hindsight(8)
        return
    batch = as_numpy(fill.buffer.sample_hindsight(64))
    episode, step = _ids_and_steps(batch.observations)
    goal_episode, goal_state = _ids_and_steps(batch.goals)
    assert set(episode) <= set(sampleable)
    np.testing.assert_array_equal(goal_episode, episode)
    assert np.all(goal_state > step)
    assert np.all(goal_state <= [sampleable[ep] for ep in episode])
    np.testing.assert_array_equal(batch.actions[:, 0], step)


@property_settings
@given(buffer_cases)
def test_original_tuple_carries_its_episode_goal_final_state_and_remaining_steps(case):
    fill, _, sampleable = _filled(case)
    if not sampleable:
        return
    batch = as_numpy(fill.buffer.sample_original(64))
    episode, step = _ids_and_steps(batch.observations)
    lengths = np.array([sampleable[ep] for ep in episode])
    np.testing.assert_array_equal(batch.desired_goals, np.stack([episode, -np.ones_like(episode)], 1))
    np.testing.assert_array_equal(batch.final_achieved_goals, np.stack([episode, lengths], 1))
    np.testing.assert_array_equal(batch.steps_to_end, lengths - step)
    assert np.all(batch.steps_to_end >= 1)


@property_settings
@given(buffer_cases)
def test_distance_pairs_respect_the_threshold_and_episode_boundaries(case):
    fill, threshold, sampleable = _filled(case)
    if len(sampleable) < 2:
        return
    pairs = as_numpy(fill.buffer.sample_distance_pairs(64, threshold))
    episode, anchor = _ids_and_steps(pairs.anchors)
    lengths = np.array([sampleable[ep] for ep in episode])
    assert set(episode) <= set(sampleable)
    assert np.all((anchor >= 0) & (anchor <= lengths))

    near_episode, near = _ids_and_steps(pairs.near)  # D+ (eq. 6)
    np.testing.assert_array_equal(near_episode, episode)
    assert np.all(np.abs(near - anchor) <= threshold)
    assert np.all((near >= 0) & (near <= lengths))

    far_episode, far = _ids_and_steps(pairs.far)  # D-1 (eq. 7)
    np.testing.assert_array_equal(far_episode, episode)
    has_far = pairs.has_far_partner
    assert np.all(np.abs(far - anchor)[has_far] > threshold)
    assert np.all((far >= 0) & (far <= lengths))
    # a far partner is missing only where the episode has none
    no_far_possible = (anchor - threshold <= 0) & (anchor + threshold >= lengths)
    np.testing.assert_array_equal(~has_far, no_far_possible)

    other_episode, other_state = _ids_and_steps(pairs.other_episode)  # D-2 (eq. 8)
    assert np.all(other_episode != episode)
    assert set(other_episode) <= set(sampleable)
    assert np.all(other_state <= [sampleable[ep] for ep in other_episode])


def _eight_episodes_of_50() -> EpisodeReplayBuffer:
    fill = TaggedFill(EpisodeReplayBuffer(400, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[50]])
    fill.add(400)
    np.random.seed(0)
    return fill.buffer


def test_triangle_kernel_puts_most_mass_on_the_anchor():
    pairs = as_numpy(_eight_episodes_of_50().sample_distance_pairs(20_000, threshold=5))
    _, anchor = _ids_and_steps(pairs.anchors)
    _, near = _ids_and_steps(pairs.near)
    inner = (anchor >= 5) & (anchor <= 45)  # no clipping at the episode's ends
    offsets = np.abs(near - anchor)[inner]
    frequencies = np.bincount(offsets, minlength=6) / len(offsets)
    # round(j'), j' ~ triangle(-5, 0, 5): P(0) = 0.19, P(|o| = k) = 2 * 0.19 * (5 - k) / 5 roughly, decreasing
    assert frequencies[0] == pytest.approx(0.19, abs=0.02)
    assert np.all(np.diff(frequencies[1:]) < 0)
    assert frequencies[5] < 0.02


def test_discounted_hindsight_goals_follow_the_truncated_geometric():
    batch = as_numpy(_eight_episodes_of_50().sample_hindsight(20_000, future_discount=0.5))
    goal_episode, goal_state = _ids_and_steps(batch.goals)
    episode, step = _ids_and_steps(batch.observations)
    np.testing.assert_array_equal(goal_episode, episode)
    offsets = goal_state - step
    assert offsets.min() == 1 and np.all(goal_state <= 50)
    far_from_the_end = offsets[step <= 40]  # T - t >= 10: truncation moves under 0.1% of the mass
    frequencies = np.bincount(far_from_the_end, minlength=4)[1:4] / len(far_from_the_end)
    np.testing.assert_allclose(frequencies, [0.5, 0.25, 0.125], atol=0.015)
    last_step = offsets[step == 49]  # one state left: the offset can only be 1
    assert len(last_step) and np.all(last_step == 1)


def test_buffer_pickled_with_separate_start_and_length_arrays_loads_and_samples_the_same():
    buffer = _eight_episodes_of_50()
    old_layout = dict(buffer.__dict__)  # the layout before start and length shared one record
    bounds = old_layout.pop("episode_bounds")
    old_layout["episode_start"], old_layout["episode_length"] = (
        bounds[..., 0].astype(np.int64),
        bounds[..., 1].astype(np.int64),
    )
    loaded = EpisodeReplayBuffer.__new__(EpisodeReplayBuffer)
    loaded.__setstate__(pickle.loads(pickle.dumps(old_layout)))
    np.testing.assert_array_equal(loaded.episode_bounds, bounds)
    batches = []
    for sampled in (buffer, loaded):
        np.random.seed(3)
        batches.append(as_numpy(sampled.sample_distance_pairs(64, threshold=5)))
    for expected, got in zip(*batches, strict=True):
        np.testing.assert_array_equal(expected, got)


def test_episode_longer_than_the_buffer_is_refused():
    fill = TaggedFill(EpisodeReplayBuffer(10, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[11]])
    fill.add(10)
    with pytest.raises(ValueError, match="longer than the buffer"):
        fill.add(1)


def test_discarded_unfinished_episode_is_never_sampled():
    buffer = EpisodeReplayBuffer(100, OBSERVATION_SPACE, ACTION_SPACE, device="cpu")
    fill = TaggedFill(buffer, [[6]])
    fill.add(9)  # episode 0 finished, episode 1 half way
    buffer.discard_unfinished_episodes()
    fill.current[0] = fill._new_episode(0)  # the env was reset: episode 2 starts afresh
    fill.add(6)
    episode, _ = _ids_and_steps(buffer.sample_original(500).observations)
    assert set(episode) == {0, 2}


def test_other_episode_pairs_never_fail_while_two_episodes_exist():
    fill = TaggedFill(EpisodeReplayBuffer(4000, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[3000, 1]])
    fill.add(3001)  # one episode of 3000 transitions, one of 1
    np.random.seed(0)
    for _ in range(20):
        pairs = as_numpy(fill.buffer.sample_distance_pairs(256, threshold=5))
        episode, _ = _ids_and_steps(pairs.anchors)
        other_episode, _ = _ids_and_steps(pairs.other_episode)
        np.testing.assert_array_equal(other_episode, 1 - episode)


def test_other_episodes_are_drawn_uniformly_by_episode():
    fill = TaggedFill(EpisodeReplayBuffer(400, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[100, 10, 10]])
    fill.add(120)
    np.random.seed(1)
    pairs = as_numpy(fill.buffer.sample_distance_pairs(20_000, threshold=2))
    episode, _ = _ids_and_steps(pairs.anchors)
    other_episode, _ = _ids_and_steps(pairs.other_episode)
    from_long = other_episode[episode == 0]  # the two short episodes, equally often despite their size
    assert np.mean(from_long == 1) == pytest.approx(0.5, abs=0.03)


def test_rare_finished_transitions_are_still_sampled_uniformly():
    fill = TaggedFill(EpisodeReplayBuffer(400, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[2, 300]])
    fill.add(200)  # one finished episode of 2 transitions, 198 of a running one
    assert np.count_nonzero(fill.buffer.episode_length) == 2
    np.random.seed(0)
    episode, step = _ids_and_steps(as_numpy(fill.buffer.sample_hindsight(2000)).observations)
    assert set(episode) == {0} and np.mean(step == 0) == pytest.approx(0.5, abs=0.05)


def test_samplers_return_typed_tensor_batches_on_the_buffer_device():
    fill = TaggedFill(EpisodeReplayBuffer(100, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[6]])
    fill.add(30)
    hindsight, original = fill.buffer.sample_hindsight(4), fill.buffer.sample_original(3)
    assert type(hindsight).__name__ == "HindsightSamples" and type(original).__name__ == "OriginalGoalSamples"
    assert hindsight.goals.shape == (4, 2) and original.steps_to_end.shape == (3,)
    assert all(isinstance(field, th.Tensor) and field.device.type == "cpu" for field in (*hindsight, *original))
    pairs = fill.buffer.sample_distance_pairs(5, threshold=2)
    assert type(pairs).__name__ == "DistancePairs" and pairs.anchors.shape == (5, 2) and pairs.has_far_partner.dtype == th.bool


def test_nan_observation_is_refused_with_the_key_named():
    buffer = EpisodeReplayBuffer(10, OBSERVATION_SPACE, ACTION_SPACE, device="cpu")
    obs = {key: np.zeros((1, 2), np.float32) for key in OBSERVATION_SPACE.spaces}
    bad = {**obs, "achieved_goal": np.array([[np.nan, 0.0]], np.float32)}
    with pytest.raises(ValueError, match="'achieved_goal' contains NaN"):
        buffer.add(obs, bad, np.zeros((1, 1)), np.zeros(1), np.zeros(1), [{}])
