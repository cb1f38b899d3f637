"""A new algorithm, registered by one entry of ``ALGORITHMS``, runs in the grid's harness unchanged."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from gcslnf_reproduction.identity import configuration
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec
from tests.algorithm_checks import POINT_MASS, ToyGCSL


def test_the_toy_runs_in_the_grid_harness_and_round_trips(toy, tmp_path):
    spec = RunSpec("toy", "point_mass", 0, 300, eval_freq=150, eval_episodes=2, final_episodes=3,
                   overrides=(("random_episodes", 2),))  # fmt: skip
    assert configuration(spec)["model_class"] == "ToyGCSL"
    result = run(spec, tmp_path)
    assert [point["steps"] for point in result["curve"]] == [150, 300] and result["updates"] > 0
    model = toy.make(gym.make(POINT_MASS), random_episodes=2, seed=0).learn(200)
    model.save(tmp_path / "toy")
    observation = {key: np.zeros((3, 2), np.float32) for key in ("observation", "achieved_goal", "desired_goal")}
    np.testing.assert_array_equal(ToyGCSL.load(tmp_path / "toy").predict(observation)[0], model.predict(observation)[0])
