"""Property tests of ``GoalTransitionBuffer.sample_goal_transitions`` on tagged episodes (see tests/test_episode_buffer.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sb3_gcslnf.common.goal_transitions import GoalTransitionBuffer
from tests.test_episode_buffer import (
    ACTION_SPACE,
    OBSERVATION_SPACE,
    TaggedFill,
    _filled,
    _ids_and_steps,
    as_numpy,
    buffer_cases,
    property_settings,
)


def negative_l1(achieved: np.ndarray, goals: np.ndarray) -> np.ndarray:
    return -np.abs(achieved - goals).sum(axis=1)


@property_settings
@given(buffer_cases, st.sampled_from([0.0, 0.3, 1.0]))
def test_goal_transitions_follow_their_episode_and_relabel_only_with_future_goals(case, relabel_fraction):
    fill, _, sampleable = _filled(case, GoalTransitionBuffer)
    if not sampleable:
        with pytest.raises(RuntimeError, match="no finished episode"):
            fill.buffer.sample_goal_transitions(8, relabel_fraction, negative_l1)
        return
    batch = as_numpy(fill.buffer.sample_goal_transitions(64, relabel_fraction, negative_l1))
    episode, step = _ids_and_steps(batch.observations)
    lengths = np.array([sampleable[ep] for ep in episode])
    assert set(episode) <= set(sampleable)
    np.testing.assert_array_equal(batch.actions[:, 0], step)
    np.testing.assert_array_equal(batch.next_observations, np.stack([episode, step + 1], 1))
    np.testing.assert_array_equal(batch.next_achieved_goals, np.stack([episode, step + 1], 1))
    np.testing.assert_array_equal(batch.terminated, step + 1 == lengths)  # TaggedFill's dones carry no time limit
    np.testing.assert_allclose(batch.rewards, negative_l1(batch.next_achieved_goals, batch.goals))

    relabelled = batch.relabelled
    if relabel_fraction in (0.0, 1.0):
        assert np.all(relabelled == bool(relabel_fraction))
    goal_episode, goal_state = _ids_and_steps(batch.goals)
    np.testing.assert_array_equal(goal_episode, episode)
    np.testing.assert_array_equal(goal_state[~relabelled], -1)  # the desired goal (ep, -1)
    np.testing.assert_array_equal(batch.goal_offsets[~relabelled], 0)
    assert np.all(goal_state[relabelled] > step[relabelled])
    assert np.all(goal_state[relabelled] <= lengths[relabelled])
    np.testing.assert_array_equal(batch.goal_offsets[relabelled], (goal_state - step)[relabelled])


def test_relabel_fraction_and_future_goals_are_uniform():
    fill = TaggedFill(GoalTransitionBuffer(400, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[10]])
    fill.add(400)
    np.random.seed(0)
    batch = as_numpy(fill.buffer.sample_goal_transitions(20_000, 0.3, negative_l1))
    assert batch.relabelled.mean() == pytest.approx(0.3, abs=0.02)
    _, step = _ids_and_steps(batch.observations)
    first = batch.relabelled & (step == 0)  # i uniform over 1..10
    frequencies = np.bincount(batch.goal_offsets[first], minlength=11)[1:] / first.sum()
    np.testing.assert_allclose(frequencies, 0.1, atol=0.03)


def test_time_limit_is_not_a_termination():
    buffer = GoalTransitionBuffer(20, OBSERVATION_SPACE, ACTION_SPACE, device="cpu")
    obs = {key: np.zeros((1, 2), np.float32) for key in OBSERVATION_SPACE.spaces}
    for t in range(4):
        done = np.array([t == 3])
        buffer.add(obs, obs, np.full((1, 1), t), np.zeros(1), done, [{"TimeLimit.truncated": bool(done[0])}])
    batch = as_numpy(buffer.sample_goal_transitions(200, 1.0, negative_l1))
    assert batch.actions.max() == 3 and not batch.terminated.any()
