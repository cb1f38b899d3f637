"""Adding an algorithm is its folder plus one registry entry: a toy algorithm, registered by one entry of
``ALGORITHMS``, gets its rl-zoo3 file, its zoo registration and search space, and runs in the grid's harness."""

from __future__ import annotations

import functools

import gymnasium as gym
import numpy as np
import pytest
import yaml

from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS, GCSL, AlgorithmEntry
from sb3_gcslnf.experiments.identity import configuration
from sb3_gcslnf.experiments.runs import run
from sb3_gcslnf.experiments.spec import RunSpec
from sb3_gcslnf.zoo.hyperparams import action_space_of, file_text
from tests.algorithm_checks import POINT_MASS


class ToyGCSL(GCSL):
    """A new algorithm as a user would add one (here: GCSL with another name and default batch size).

    :param batch_size: hindsight tuples per gradient step (64 here).
    :param kwargs: as ``GCSL``.
    """

    def __init__(self, policy, env, batch_size: int = 64, **kwargs):
        super().__init__(policy, env, batch_size=batch_size, **kwargs)


@pytest.fixture
def toy(monkeypatch):
    entry = AlgorithmEntry(
        "toy", "Toy", ToyGCSL, functools.partial(ToyGCSL, "MultiInputPolicy"), ToyGCSL.supported_action_spaces()
    )
    monkeypatch.setitem(ALGORITHMS, "toy", entry)
    return entry


def test_one_registry_entry_gives_the_rl_zoo3_file_and_registration(toy):
    entries = yaml.safe_load(file_text("toy").split("\n\n", 1)[1])
    assert list(entries) == [env_id for env_id in ENVIRONMENTS if toy.supports(action_space_of(env_id))]
    assert entries[POINT_MASS]["batch_size"] == 64  # its own constructor's default, restated nowhere by hand
    import rl_zoo3.hyperparams_opt
    import rl_zoo3.utils

    from sb3_gcslnf.zoo import register_with_zoo

    register_with_zoo()
    assert rl_zoo3.utils.ALGOS["toy"] is ToyGCSL and "toy" in rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER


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
