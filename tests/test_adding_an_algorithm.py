"""Adding an algorithm is its folder plus one registry entry: a toy algorithm, registered by one entry of
``ALGORITHMS``, gets its rl-zoo3 file, its zoo registration and search space, and runs in the grid's harness."""

from __future__ import annotations

import yaml

from sb3_gcslnf import ENVIRONMENTS
from sb3_gcslnf.zoo.hyperparams import action_space_of, file_text
from tests.algorithm_checks import POINT_MASS, ToyGCSL


def test_one_registry_entry_gives_the_rl_zoo3_file_and_registration(toy):
    entries = yaml.safe_load(file_text("toy").split("\n\n", 1)[1])
    assert list(entries) == [env_id for env_id in ENVIRONMENTS if toy.supports(action_space_of(env_id))]
    assert entries[POINT_MASS]["batch_size"] == 64  # its own constructor's default, restated nowhere by hand
    import rl_zoo3.hyperparams_opt
    import rl_zoo3.utils

    from sb3_gcslnf.zoo import register_with_zoo

    register_with_zoo()
    assert rl_zoo3.utils.ALGOS["toy"] is ToyGCSL and "toy" in rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER
