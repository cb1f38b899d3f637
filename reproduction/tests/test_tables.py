"""The paper's table rows agree with the algorithm and env registries, and hold the paper's figures cell by cell."""

from __future__ import annotations

import gymnasium as gym
import pytest

from gcslnf_reproduction.tables import EXTRA_3, EXTRA_4, ROWS, TABLE_3, TABLE_4
from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS


def test_every_registered_algorithm_is_a_column_of_the_tables():
    assert {*TABLE_3, *TABLE_4, *EXTRA_3, *EXTRA_4} == set(ALGORITHMS)


@pytest.mark.parametrize("row", ROWS.values(), ids=lambda row: row.name)
def test_each_row_reports_its_envs_metrics_for_algorithms_that_support_it(row):
    env_entry = ENVIRONMENTS[row.env_id]
    assert row.metrics == env_entry.table_metrics
    assert row.algorithms in (TABLE_3, TABLE_4)
    discrete = row.algorithms == TABLE_3
    assert row.extra_algorithms == (EXTRA_3 if discrete else EXTRA_4)
    assert row.all_algorithms == row.algorithms + row.extra_algorithms
    assert all(set(row.extra_algorithms).isdisjoint(cells) for cells in row.paper.values())  # no figure in the paper
    for algorithm in row.all_algorithms:
        supported = ALGORITHMS[algorithm].action_spaces
        assert (gym.spaces.Discrete in supported) if discrete else (gym.spaces.Box in supported), algorithm
    assert row.steps in (30_000, 50_000)
    assert row.initial_bias == (row.name == "initial_bias")
    if row.initial_bias:
        assert env_entry.initial_bias_action is not None


def test_the_papers_figures_are_read_cell_by_cell():
    assert ROWS["four_room"].paper["distance"]["gcslnf"] == (0.495, 0.089)
    assert ROWS["lidar"].paper["position_distance"]["wgcsl"] == (0.379, 0.043)
    assert ROWS["fetch_push"].paper["distance"]["her_ddpg"] == (0.171, 0.003)
    assert list(ROWS) == [
        "point_mass", "initial_bias", "obstacle", "four_room", "lidar", "pusher",
        "car_point_mass", "car_four_room", "fetch_reach", "fetch_push",
    ]  # fmt: skip
