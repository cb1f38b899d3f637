"""The calibration's score of an env reading and its lower bound before every scored column has its runs."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from gcslnf_reproduction.tables import ROWS
from reproduction.tests.benchmark_scripts import load_benchmark

calibration = load_benchmark("calibration")
PAPER = ROWS["pusher"].paper


def runs_at(factors: dict[str, tuple[float, int]]):
    """Fake sweep results: algorithm -> (factor times the paper's figure of every metric, number of seeds)."""

    def load_results(folder):
        algo = folder.name
        factor, seeds = factors.get(algo, (1.0, 0))
        final = {metric: factor * PAPER[metric][algo].mean for metric in PAPER}
        return {("pusher", f"{algo}-goal_inside"): [{"final": final}] * seeds}

    return load_results


@pytest.fixture
def runs(tmp_path):
    for algo in calibration.CALIBRATED["pusher"].scored:
        (tmp_path / algo).mkdir()
    return tmp_path


def test_a_reading_is_scored_once_every_column_has_its_seeds(runs, monkeypatch):
    monkeypatch.setattr(calibration, "load_results", runs_at({"gcsl": (math.e, 3), "wgcsl": (1.0, 3), "her_dqn": (1.0, 3)}))
    value, bound, cells, seeds = calibration.score("pusher", "goal_inside", runs)
    assert value == pytest.approx(2 / 6)  # gcsl's two cells e times the paper's: |log e| each, over 6 cells
    assert bound == value
    assert seeds == {"gcsl": 3, "wgcsl": 3, "her_dqn": 3}
    assert cells["gcsl/puck_distance"] == pytest.approx(math.e * PAPER["puck_distance"]["gcsl"].mean)


def test_before_that_the_finished_columns_bound_the_score_and_rule_a_reading_out(runs, monkeypatch):
    monkeypatch.setattr(calibration, "load_results", runs_at({"gcsl": (math.e, 3), "wgcsl": (1.0, 3), "her_dqn": (5.0, 1)}))
    value, bound, _, seeds = calibration.score("pusher", "goal_inside", runs)
    assert value is None and seeds["her_dqn"] == 1
    assert bound == pytest.approx(2 / 6)  # her_dqn's single run does not count towards the bound
    measured = {"score": value, "bound": bound}
    assert calibration.score_cell(measured, best=0.2) == ">= 0.333, out"
    assert calibration.score_cell(measured, best=0.5) == ">= 0.333"
    assert calibration.score_cell({"score": 0.25, "bound": 0.25}, best=0.2) == "0.250"


def test_a_reading_of_another_unit_has_the_other_readings_runs_rescaled(runs, monkeypatch):
    """LiDAR's position in units of the map's side (200) instead of half of it: the half-side reading's runs,
    halved; the registered reading (in half-sides) has the runs of its twin that names the former unit."""
    assert calibration.runs_of("lidar", "default") == ("center_start_uniform_heading", {})
    side = calibration.runs_of("lidar", "center_start_uniform_heading_side_unit")
    assert side == ("center_start_uniform_heading", {"position_distance": 0.5})
    assert calibration.runs_of("lidar", "center_start") == ("center_start", {})
    assert calibration.source_of("lidar", "center_start_side_unit") == "center_start"
    assert calibration.runs_of("pusher", "ee_body") == ("ee_body", {})  # no unit keyword: its own runs
    assert calibration.runs_of("lidar", "raw_scan") == ("raw_scan", {})  # added on the side unit: its own runs
    paper = ROWS["lidar"].paper

    def load_results(folder):
        final = {metric: paper[metric][folder.name].mean for metric in paper}
        return {("lidar", f"{folder.name}-uniform_start_quarter_heading"): [{"final": final}] * 3}

    monkeypatch.setattr(calibration, "load_results", load_results)
    for algo in calibration.CALIBRATED["lidar"].scored:
        (runs / algo).mkdir(exist_ok=True)
    value, _, cells, _ = calibration.score("lidar", "uniform_start_quarter_heading_side_unit", runs)
    assert cells["gcsl/position_distance"] == pytest.approx(0.5 * paper["position_distance"]["gcsl"].mean)
    assert cells["gcsl/orientation_distance"] == paper["orientation_distance"]["gcsl"].mean
    assert value == pytest.approx(np.log(2) / 2)  # the three position cells |log 0.5| each, over 6 cells


def test_a_reading_without_runs_is_unbounded_and_a_cell_at_zero_is_infinitely_far(runs, monkeypatch):
    monkeypatch.setattr(calibration, "load_results", runs_at({}))
    value, bound, cells, _ = calibration.score("pusher", "goal_inside", runs)
    assert value is None and bound == 0.0 and cells == {}
    assert calibration.score_cell({"score": value, "bound": bound}, best=0.5) == "—"
    monkeypatch.setattr(calibration, "load_results", runs_at({"gcsl": (0.0, 3), "wgcsl": (1.0, 3), "her_dqn": (1.0, 3)}))
    assert calibration.score("pusher", "goal_inside", runs)[0] == np.inf


def test_the_levels_and_gates_are_kept_where_the_env_and_arguments_are_the_same(tmp_path, monkeypatch):
    monkeypatch.setattr(calibration, "RESULTS", tmp_path)
    three_blocks = calibration.READINGS["lidar"]["three_blocks"]  # tuples in the code, lists in the json
    env = calibration.resolved_env("lidar", three_blocks)
    readings = {
        "three_blocks": {"env": env, "levels": {"stay": 1}, "gate": {"held_out_accuracy": 0.7}},
        # measured on another env: another sensor range, or the same keywords before a default changed
        "range50": {"env": {**env, "max_range": 60.0}, "levels": {"stay": 2}, "gate": {}},
        "default": {"env": {**calibration.resolved_env("lidar", {}), "start": "uniform"}, "levels": {}, "gate": {}},
        "gone": {"env": env, "levels": {}, "gate": {}},  # a reading no longer listed
    }
    (tmp_path / "lidar.json").write_text(json.dumps({"args": {"episodes": 300, "steps": 3000}, "readings": readings}))
    same = argparse.Namespace(episodes=300, steps=3000)
    kept = calibration.kept_measurements("lidar", same)
    assert kept == {"three_blocks": {"levels": {"stay": 1}, "gate": {"held_out_accuracy": 0.7}}}
    assert calibration.kept_measurements("lidar", argparse.Namespace(episodes=300, steps=1000)) == {}
    assert calibration.kept_measurements("pusher", same) == {}  # no json for the row


def test_the_do_nothing_score_is_the_score_of_the_stay_levels_in_every_column(runs, monkeypatch):
    """The stay agent's score: its final distances given to the score in place of every scored column's."""
    stay = {"puck_distance": 0.4, "ee_distance": 0.5}
    expected = np.mean([abs(np.log(stay[metric] / PAPER[metric][algo].mean))
                        for algo in ("gcsl", "wgcsl", "her_dqn") for metric in PAPER])  # fmt: skip
    assert calibration.level_score("pusher", stay) == pytest.approx(expected)

    def load_results(folder):  # every column's runs end where the stay agent does
        return {("pusher", f"{folder.name}-goal_inside"): [{"final": stay}] * 3}

    monkeypatch.setattr(calibration, "load_results", load_results)
    assert calibration.score("pusher", "goal_inside", runs)[0] == pytest.approx(expected)
    assert calibration.level_score("pusher", {**stay, "ee_distance": 0.0}) == np.inf  # a level at 0 is infinitely far


def test_the_table_shows_the_do_nothing_scores_and_marks_the_readings_added_later():
    levels = {name: {"puck_distance": 0.4, "ee_distance": 0.5} for name in ("random", "stay", "scripted")}
    entry = {"kwargs": {}, "levels": levels, "gate": {"moved_share": 0.1, "mean_displacement": 0.01}, "cells": {},
             "seeds": {"gcsl": 0, "wgcsl": 0, "her_dqn": 0}, "score": 0.56, "bound": 0.56, "stay_score": 0.229,
             "random_score": 0.273, "added": calibration.ADDED["pusher"]["default"], "runs_of": "default"}  # fmt: skip
    first = {**entry, "kwargs": {"goal_region": None}, "added": None, "runs_of": "goal_inside", "stay_score": 0.209}
    lines = calibration.table("pusher", {"default": entry, "goal_inside": first}, best=0.56).splitlines()
    assert lines[0].endswith("| runs | score | stay's score | random's score |")
    assert lines[1].count("---") == lines[0].count("|") - 1
    assert lines[2].startswith("| default † |") and lines[2].endswith("| 0.560 | 0.229 | 0.273 |")
    assert lines[3].startswith("| goal_inside |") and lines[3].endswith("| 0.560 | 0.209 | 0.273 |")
    assert lines[-1] == f"† added {calibration.LATER}."
    assert "† added" not in calibration.table("pusher", {"goal_inside": first}, best=0.56)
