"""The library's rl-zoo3 files agree with the grid: each entry trains for the budget of the first table row on its
env, with that row's exceptions, and nothing else of the package's algorithms' constructors; the pretrained agents
are trained from these entries."""

from __future__ import annotations

import inspect

import pytest
import yaml

from gcslnf_reproduction.tables import ROWS, TableRow
from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS
from sb3_gcslnf.zoo.launcher import HYPERPARAMS

# the entries of the package's envs, the grid's; the files' entries of gymnasium-robotics' tasks are no row's
FILES = {
    name: {env_id: entry for env_id, entry in yaml.safe_load((HYPERPARAMS / f"{name}.yml").read_text()).items()
           if env_id in ENVIRONMENTS}
    for name in ALGORITHMS
}  # fmt: skip


def first_row(env_id: str) -> TableRow:
    return next(row for row in ROWS.values() if row.env_id == env_id)


@pytest.mark.parametrize("name", ALGORITHMS)
def test_each_entry_takes_the_budget_of_the_first_row_on_its_env(name):
    for env_id, entry in FILES[name].items():
        assert entry["n_timesteps"] == first_row(env_id).steps, env_id


PACKAGE_ALGORITHMS = [name for name, entry in ALGORITHMS.items() if hasattr(entry.model_class, "supported_action_spaces")]


@pytest.mark.parametrize("name", PACKAGE_ALGORITHMS)
def test_the_package_algorithms_entries_hold_the_rows_exceptions_and_nothing_more(name):
    parameters = set(inspect.signature(ALGORITHMS[name].model_class.__init__).parameters) - {"policy"}
    for env_id, entry in FILES[name].items():
        written = {key: value for key, value in entry.items() if key in parameters}
        assert written == first_row(env_id).algorithm_kwargs.get(name, {}), env_id


def test_the_tqc_entries_take_rl_zoo3s_fetch_reach_settings_where_the_row_names_them():
    for env_id, entry in FILES["her_tqc"].items():
        chosen = first_row(env_id).algorithm_kwargs.get("her_tqc", {}).get("entry", "FetchPush")
        assert entry.get("normalize", False) == (chosen == "FetchReach"), env_id


def test_a_rows_exception_reaches_the_zoo_entry_of_its_env():
    assert ROWS["car_four_room"].algorithm_kwargs["gcslnf"] == {"future_discount": 0.9}
    assert FILES["gcslnf"]["sb3_gcslnf/CarFourRoom-v0"]["future_discount"] == 0.9
    assert "future_discount" not in FILES["gcslnf"]["sb3_gcslnf/CarPointMass-v0"]
