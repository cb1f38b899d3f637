"""Slow learning checks: every discrete algorithm reaches its point-mass figure of the paper's Table 3 (mean +
std) at the grid's budget, seed 0, built, trained and evaluated as the experiment harness does a run
(``build_model``, 30k env steps, 100 greedy episodes with the final evaluation's seeds)."""

from __future__ import annotations

import pytest

from gcslnf_reproduction.evaluation import evaluate
from gcslnf_reproduction.spec import FINAL_SEED, RunSpec, build_model
from gcslnf_reproduction.tables import ROWS

POINT_MASS = ROWS["point_mass"]


@pytest.mark.slow
@pytest.mark.parametrize("algo", list(POINT_MASS.paper["distance"]))
def test_point_mass_reaches_the_papers_figure(algo):
    spec = RunSpec(algo, POINT_MASS.name, seed=0, steps=POINT_MASS.steps)
    model = build_model(spec).learn(spec.steps)
    distance = evaluate(model, POINT_MASS.env_id, 100, FINAL_SEED)["distance"]
    paper = POINT_MASS.paper["distance"][algo]
    print(f"{algo}: final distance {distance:.3f}, the paper's {paper.mean} +- {paper.std}")
    assert distance <= paper.mean + paper.std
