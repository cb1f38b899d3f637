"""The no-learning levels: measured as the grid evaluates a run, shipped for every row, and read by the report."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from gcslnf_reproduction.levels import load_levels, measure, not_learned, stay_policy
from gcslnf_reproduction.report import row_lines
from gcslnf_reproduction.report.cells import learned_mark
from gcslnf_reproduction.tables import ROWS


@pytest.mark.parametrize("row", ROWS.values(), ids=lambda row: row.name)
def test_every_row_has_its_stay_and_random_levels_for_each_metric(row):
    levels = load_levels()[row.name]
    assert set(levels) == {"stay", "random"}
    assert all(set(levels[kind]) == set(row.metrics) for kind in levels)
    assert all(np.isfinite(value) and value >= 0 for kind in levels for value in levels[kind].values())


def test_the_stay_policy_takes_an_action_that_leaves_the_agent_where_it_is():
    env = gym.make("sb3_gcslnf/PointMass-v0", noise_std=0.0)
    observation, _ = env.reset(seed=3)
    action = stay_policy("sb3_gcslnf/PointMass-v0", env.action_space).predict(
        {"observation": observation["observation"][None]}
    )[0]
    after, *_ = env.step(int(action[0]))
    np.testing.assert_array_equal(after["achieved_goal"], observation["achieved_goal"])
    box = gym.make("sb3_gcslnf/CarPointMass-v0").action_space
    np.testing.assert_array_equal(stay_policy("sb3_gcslnf/CarPointMass-v0", box).action, np.zeros(box.shape))


def test_the_shipped_levels_are_what_the_grid_evaluation_measures_now():
    assert measure("point_mass") == load_levels()["point_mass"]


def test_a_cell_within_5_percent_of_the_stay_level_or_above_it_is_marked_not_learned():
    levels = {
        "pusher": {"stay": {"puck_distance": 0.5, "ee_distance": 0.0}, "random": {"puck_distance": 0.5, "ee_distance": 0.5}}
    }
    assert not_learned(0.48, 0.5) and not_learned(0.6, 0.5) and not not_learned(0.47, 0.5)
    assert learned_mark(0.49, "pusher", "puck_distance", levels) == " ∅"
    assert learned_mark(0.40, "pusher", "puck_distance", levels) == ""
    assert learned_mark(0.40, "pusher", "ee_distance", levels) == ""  # a stay level of 0 tells nothing
    results = {("pusher", "gcslnf"): [{"final": {"puck_distance": 0.49, "ee_distance": 0.2}, "configuration": {"steps": 1}}]}
    puck, _, ee, _ = row_lines(ROWS["pusher"], results, levels=levels)
    assert "0.500 / 0.500" in puck and "**0.490 ± 0.000** (1) ∅" in puck and "∅" not in ee
