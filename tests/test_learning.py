"""GCSL-NF learns point mass: the final distance ends far below a random policy's (about 1.05,
reproduction/benchmarks/results/envs_bounds.md)."""

import gymnasium as gym
import pytest

from sb3_gcslnf import GCSLNF, evaluate_final_distance

POINT_MASS = "sb3_gcslnf/PointMass-v0"
RANDOM_POLICY_DISTANCE = 1.05


def final_distance(steps: int, seed: int) -> float:
    model = GCSLNF("MultiInputPolicy", gym.make(POINT_MASS), seed=seed).learn(steps)
    return float(evaluate_final_distance(model, gym.make(POINT_MASS), n_episodes=50)["distance"].mean())


def test_short_run_already_beats_a_random_policy_by_far():
    assert final_distance(3_000, seed=0) < 0.4 * RANDOM_POLICY_DISTANCE


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_point_mass_reaches_the_papers_accuracy_range(seed):
    assert final_distance(15_000, seed=seed) < 0.15
