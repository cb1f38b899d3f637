"""reproduction/benchmarks/probes/still_floor.py: the zero-action policy under the grid's final evaluation, and the
table beside it."""

import numpy as np
import pytest

from reproduction.tests.benchmark_scripts import load_benchmark

still_floor = load_benchmark("still_floor")


def test_the_car_that_never_accelerates_ends_where_it_starts_at_rest():
    floor = still_floor.floor_of("car_point_mass")
    assert floor["velocity_distance"] == pytest.approx(0.0, abs=1e-9)  # goals are at rest, and so is the car
    assert floor["position_distance"] > 0.1


def test_a_discrete_row_is_refused_by_name():
    with pytest.raises(ValueError, match="point_mass: a zero action needs a Box action space"):
        still_floor.floor_of("point_mass")


def test_each_run_of_the_row_is_listed_with_its_gap_to_the_floor():
    results = {
        ("fetch_push", "gcsl"): [{"configuration": {"seed": 0}, "final": {"distance": 0.25, "gripper_object_distance": 0.5}}],
        ("fetch_reach", "gcsl"): [{"configuration": {"seed": 0}, "final": {"distance": 0.01}}],
    }
    lines = still_floor.row_table("fetch_push", {"distance": 0.2, "gripper_object_distance": 0.1}, results)
    assert lines[4] == "| zero action (the floor) | 0.2000 |  | 0.100 |"
    assert lines[5:] == ["| gcsl, seed 0 | 0.2500 | +0.0500 | 0.500 |", ""]


def test_the_still_policy_acts_zero_for_every_env_of_the_batch():
    import gymnasium as gym

    action, state = still_floor.StillPolicy(gym.spaces.Box(-1, 1, (4,))).predict({"observation": np.zeros((3, 10))})
    assert state is None and action.shape == (3, 4) and not action.any()
