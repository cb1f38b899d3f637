"""``benchmarks/probes/obstacle_failures.py``'s split of the obstacle's episodes: the straight line blocked or free, and
among the blocked ones whether an axis-first path misses the disc or only a detour does."""

from __future__ import annotations

import numpy as np
import pytest

from tests.benchmark_scripts import load_benchmark


@pytest.fixture(scope="module")
def probe():
    return load_benchmark("obstacle_failures")


@pytest.mark.parametrize(
    ("start", "goal", "blocked", "detour"),
    [
        ((0.5, 0.5), (0.9, 0.9), False, False),  # far from the disc
        ((-0.8, -0.3), (0.3, 0.8), True, False),  # the line y = x + 0.5 passes 0.35 from the centre; y first misses
        ((-0.8, 0.0), (0.8, 0.0), True, True),  # straight through the centre: both axis-first paths are that line
        ((-0.6, -0.6), (0.6, 0.6), True, False),  # the diagonal is blocked, both L-shaped paths run 0.6 away
    ],
)
def test_episodes_split_by_the_straight_line_and_the_axis_first_paths(probe, start, goal, blocked, detour):
    start, goal = np.array(start), np.array(goal)
    assert probe.blocked(start, goal) is blocked
    assert probe.needs_detour(start, goal) is detour
