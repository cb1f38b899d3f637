"""The initial-bias protocol (paper 5.1.2) makes a fresh policy prefer "right"."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS, GCSLNF, apply_initial_bias
from sb3_gcslnf.her import make_her_dqn
from tests.goal_envs import ContinuousPointEnv

POINT_MASS = "sb3_gcslnf/PointMass-v0"
RIGHT = ENVIRONMENTS[POINT_MASS].initial_bias_action
DISCRETE = [name for name, entry in ALGORITHMS.items() if entry.supports(gym.make(POINT_MASS).action_space)]


def greedy_action_counts(model, n: int = 500) -> np.ndarray:
    space = model.observation_space
    rng = np.random.default_rng(0)
    obs = {key: rng.uniform(-1, 1, size=(n, 2)).astype(np.float32) for key in space.spaces}
    return np.bincount(model.predict(obs, deterministic=True)[0], minlength=5)


def test_the_point_mass_registry_names_right():
    assert RIGHT == 3  # up, down, left, right, stay


@pytest.mark.parametrize("name", DISCRETE)
def test_biased_policy_prefers_right_on_random_states_and_goals(name):
    model = ALGORITHMS[name].make(gym.make(POINT_MASS, reward_type="l2"), seed=0)
    before = greedy_action_counts(model)
    apply_initial_bias(model, RIGHT)
    after = greedy_action_counts(model)
    assert after[RIGHT] >= 0.95 * after.sum()
    assert before[RIGHT] < 0.95 * before.sum()  # a fresh policy has no such preference


def test_dqn_target_network_starts_from_the_biased_network():
    model = make_her_dqn(gym.make(POINT_MASS, reward_type="l2"), seed=0)
    apply_initial_bias(model, RIGHT)
    for online, target in zip(model.policy.q_net.parameters(), model.policy.q_net_target.parameters(), strict=True):
        th.testing.assert_close(online, target)


def test_bias_needs_discrete_actions():
    with pytest.raises(ValueError, match="Discrete action spaces"):
        apply_initial_bias(GCSLNF("MultiInputPolicy", ContinuousPointEnv(), policy_kwargs=dict(net_arch=[8])), 0)
