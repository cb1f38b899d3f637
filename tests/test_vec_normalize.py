"""With a VecNormalize env, the networks train on the scale they act on: every sampler normalises."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from tests.algorithm_checks import small_model
from tests.goal_envs import ShiftedPointEnv
from tests.test_episode_buffer import as_numpy

PACKAGE = ["gcslnf", "gcsl", "wgcsl", "her_a2c", "crl"]
SAMPLERS = ("sample_hindsight", "sample_original", "sample_goal_transitions", "sample_distance_pairs")


def normalised_env() -> VecNormalize:
    return VecNormalize(DummyVecEnv([ShiftedPointEnv]), norm_obs_keys=["observation", "desired_goal"], norm_reward=False)


def record_batches(model: GoalConditionedAlgorithm) -> list:
    """Wrap the buffer's samplers so that each batch they hand to training is kept."""
    batches = []
    for name in SAMPLERS:
        sampler = getattr(model.replay_buffer, name, None)
        if sampler is None:  # W-GCSL and HER A2C sample TD transitions, the others the episode buffer's tuples
            continue

        def recording(*args, _sampler=sampler, **kwargs):
            batch = _sampler(*args, **kwargs)
            batches.append(as_numpy(batch))
            return batch

        setattr(model.replay_buffer, name, recording)
    return batches


@pytest.mark.parametrize("name", PACKAGE)
def test_training_batches_are_on_the_scale_predict_sees(name):
    env = normalised_env()
    model = small_model(name, env=env, **({"episode_length": 20} if name in ("gcsl", "wgcsl") else {})).learn(200)
    acting = env.normalize_obs(env.get_original_obs())  # what predict sees, about 0; raw values are about 50
    assert np.all(np.abs(acting["observation"]) < 5)
    batches = record_batches(model)
    model.train(gradient_steps=1, batch_size=32)
    assert batches, "no sampler was called"
    for batch in batches:
        for field, values in batch._asdict().items():
            if values is not None and values.dtype.kind == "f" and values.ndim == 2:  # observations, goals; not flags
                assert np.abs(values).max() < 5, (type(batch).__name__, field)


def test_samplers_normalise_goals_like_the_desired_goal_and_keep_rewards_raw():
    env = normalised_env()
    model = small_model("her_a2c", env=env).learn(200)
    buffer, stats = model.replay_buffer, env.obs_rms
    raw_reward = model._rewards
    np.random.seed(3)
    raw = as_numpy(buffer.sample_goal_transitions(64, 1.0, raw_reward))
    np.random.seed(3)
    normalised = as_numpy(buffer.sample_goal_transitions(64, 1.0, raw_reward, env))

    def by(key, values):
        return np.clip((values - stats[key].mean) / np.sqrt(stats[key].var + env.epsilon), -env.clip_obs, env.clip_obs)

    np.testing.assert_allclose(normalised.observations, by("observation", raw.observations), rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(normalised.goals, by("desired_goal", raw.goals), rtol=1e-5, atol=1e-5)  # relabelled ones too
    np.testing.assert_array_equal(normalised.rewards, raw.rewards)  # compute_reward saw the raw goals
    assert np.abs(raw.goals).min() > 40  # the stored goals stay raw
