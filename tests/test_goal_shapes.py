"""Goals of any Box shape train every algorithm of the package; images are refused with a reason."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv, VecFrameStack

from sb3_gcslnf import ALGORITHMS, GCSLNF
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from tests.algorithm_checks import small_model
from tests.goal_envs import ImageGoalEnv, MatrixGoalEnv

PACKAGE_DISCRETE = [
    name for name, entry in ALGORITHMS.items()
    if issubclass(entry.model_class, GoalConditionedAlgorithm) and entry.supports(MatrixGoalEnv().action_space)
]  # fmt: skip


@pytest.mark.parametrize("name", PACKAGE_DISCRETE)
def test_matrix_goals_train_and_predict(name):
    model = small_model(name, env=MatrixGoalEnv(), **({"episode_length": 20} if name in ("gcsl", "wgcsl") else {}))
    model.learn(150)
    assert model._n_updates > 0
    observation = MatrixGoalEnv().reset(seed=0)[0]
    assert model.predict(observation, deterministic=True)[0].shape == ()


def test_matrix_goals_reach_the_distance_flattened():
    model = small_model("gcslnf", env=MatrixGoalEnv()).learn(100)
    goals = np.random.default_rng(0).uniform(-1, 1, size=(6, 2, 2)).astype(np.float32)
    assert model.predict_proximity(goals, goals[::-1]).shape == (6,)
    assert model.distance.goal_dim == 4


def test_image_observations_are_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"observation key 'observation' is an image .* encode images to vectors"):
        GCSLNF("MultiInputPolicy", ImageGoalEnv())


def test_frame_stacking_is_refused_with_the_reason():
    env = VecFrameStack(DummyVecEnv([MatrixGoalEnv]), n_stack=2)
    with pytest.raises(ValueError, match=r"frame stacking .* is not supported on goal envs"):
        GCSLNF("MultiInputPolicy", env)
