"""The calibration's score of an env reading and its lower bound before every scored column has its runs."""

from __future__ import annotations

import math

import pytest

from sb3_gcslnf.experiments.tables import ROWS
from tests.benchmark_scripts import load_benchmark

calibration = load_benchmark("calibration")
PAPER = ROWS["pusher"].paper


def runs_at(factors: dict[str, tuple[float, int]]):
    """Fake sweep results: algorithm -> (factor times the paper's figure of every metric, number of seeds)."""

    def load_results(folder):
        algo = folder.name
        factor, seeds = factors.get(algo, (1.0, 0))
        final = {metric: factor * PAPER[metric][algo].mean for metric in PAPER}
        return {("pusher", f"{algo}-reading"): [{"final": final}] * seeds}

    return load_results


@pytest.fixture
def runs(tmp_path):
    for algo in calibration.CALIBRATED["pusher"].scored:
        (tmp_path / algo).mkdir()
    return tmp_path


def test_a_reading_is_scored_once_every_column_has_its_seeds(runs, monkeypatch):
    monkeypatch.setattr(calibration, "load_results", runs_at({"gcsl": (math.e, 3), "wgcsl": (1.0, 3), "her_dqn": (1.0, 3)}))
    value, bound, cells, seeds = calibration.score("pusher", "reading", runs)
    assert value == pytest.approx(2 / 6)  # gcsl's two cells e times the paper's: |log e| each, over 6 cells
    assert bound == value
    assert seeds == {"gcsl": 3, "wgcsl": 3, "her_dqn": 3}
    assert cells["gcsl/puck_distance"] == pytest.approx(math.e * PAPER["puck_distance"]["gcsl"].mean)


def test_before_that_the_finished_columns_bound_the_score_and_rule_a_reading_out(runs, monkeypatch):
    monkeypatch.setattr(calibration, "load_results", runs_at({"gcsl": (math.e, 3), "wgcsl": (1.0, 3), "her_dqn": (5.0, 1)}))
    value, bound, _, seeds = calibration.score("pusher", "reading", runs)
    assert value is None and seeds["her_dqn"] == 1
    assert bound == pytest.approx(2 / 6)  # her_dqn's single run does not count towards the bound
    measured = {"score": value, "bound": bound}
    assert calibration.score_cell(measured, best=0.2) == ">= 0.333, out"
    assert calibration.score_cell(measured, best=0.5) == ">= 0.333"
    assert calibration.score_cell({"score": 0.25, "bound": 0.25}, best=0.2) == "0.250"
