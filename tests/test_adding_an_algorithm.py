"""Adding an algorithm is its folder plus one registry entry: a toy algorithm, registered by one entry of
``ALGORITHMS``, gets its zoo registration and search space, and trains from an rl-zoo3 file of a few lines."""

from __future__ import annotations

import argparse

import rl_zoo3.hyperparams_opt
import rl_zoo3.utils
from rl_zoo3.exp_manager import ExperimentManager

from sb3_gcslnf.zoo import register_with_zoo
from tests.algorithm_checks import POINT_MASS, ToyGCSL


def test_one_registry_entry_gives_the_zoo_registration_and_a_short_file_trains_it(toy, tmp_path):
    register_with_zoo()
    assert rl_zoo3.utils.ALGOS["toy"] is ToyGCSL and "toy" in rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER
    config = tmp_path / "toy.yml"
    config.write_text(f"{POINT_MASS}:\n  n_timesteps: 100\n  policy: MultiInputPolicy\n")
    manager = ExperimentManager(argparse.Namespace(), "toy", POINT_MASS, str(tmp_path), verbose=0, config=str(config))
    model, _ = manager.setup_experiment()
    assert type(model) is ToyGCSL and model.batch_size == 64  # its own constructor's default
