"""What a user of SB3 looks at first: the paper's metric in the logs, and errors that point to this package's
equivalent of what they tried."""

from __future__ import annotations

import pytest
from stable_baselines3.common.logger import configure

from sb3_gcslnf import ALGORITHMS
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from tests.algorithm_checks import small_model

PACKAGE = [name for name, entry in ALGORITHMS.items() if issubclass(entry.model_class, GoalConditionedAlgorithm)]


@pytest.mark.parametrize("name", PACKAGE)
def test_every_package_algorithm_logs_the_final_distance_and_success_of_its_episodes(name, tmp_path):
    model = small_model(name)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(240, log_interval=1)
    logged = (tmp_path / "progress.csv").read_text().splitlines()[0].split(",")
    assert "rollout/final_distance" in logged and "rollout/success_rate" in logged
    assert len(model.ep_distance_buffers["distance"]) > 0


@pytest.mark.parametrize("key", ["n_sampled_goal", "goal_selection_strategy"])
def test_her_buffer_arguments_name_this_packages_equivalent(key):
    with pytest.raises(ValueError, match=rf"replay_buffer_kwargs '{key}' is HerReplayBuffer's; here it is .*\(.*="):
        small_model("gcslnf", replay_buffer_kwargs={key: 4})
    with pytest.raises(ValueError, match="EpisodeReplayBuffer takes handle_timeout_termination, optimize_memory_usage"):
        small_model("gcslnf", replay_buffer_kwargs={"capacity": 4})


def test_a_missing_optional_dependency_names_the_extra_that_brings_it():
    from sb3_gcslnf.extras import require

    with pytest.raises(ImportError, match=r"no_such_module is not installed; it comes with pip install 'sb3-gcslnf\[zoo\]'"):
        require("no_such_module", "zoo")
    assert require("json", "zoo").dumps([]) == "[]"
