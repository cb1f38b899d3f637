"""Section 6.1's ablations: feedback from relabelled goals only (beta_original = 0), original goals only
(beta_plus = 0), or both; train/original_fraction = L_o / (L_o + L+) is logged in every case."""

from __future__ import annotations

import numpy as np
import pytest

from sb3_gcslnf import GCSLNF
from tests.algorithm_checks import POINT_MASS, SMALL, last_logged_row


def q_parameters(beta_plus: float, beta_original: float, **kwargs) -> list[np.ndarray]:
    model = GCSLNF(
        "MultiInputPolicy", POINT_MASS, seed=0, beta_plus=beta_plus, beta_original=beta_original, **SMALL, **kwargs
    ).learn(150)
    return [p.detach().numpy().copy() for p in model.policy.q_net.parameters()]


def same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_relabelled_goals_only_ignores_everything_that_only_l_original_uses():
    # gamma enters only L_o's weight gamma^(T - t)
    assert same(q_parameters(1.0, 0.0, gamma=0.98), q_parameters(1.0, 0.0, gamma=0.5))
    assert not same(q_parameters(1.0, 1.0, gamma=0.98), q_parameters(1.0, 1.0, gamma=0.5))


def test_original_goals_only_ignores_everything_that_only_l_plus_uses():
    # alpha enters only L+'s regularising negatives
    assert same(q_parameters(0.0, 1.0, alpha=0.2), q_parameters(0.0, 1.0, alpha=2.0))
    assert not same(q_parameters(1.0, 1.0, alpha=0.2), q_parameters(1.0, 1.0, alpha=2.0))


@pytest.mark.parametrize("beta_plus, beta_original", [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0)])
def test_original_fraction_is_logged_for_every_kind_of_feedback(tmp_path, beta_plus, beta_original):
    model = GCSLNF("MultiInputPolicy", POINT_MASS, seed=0, beta_plus=beta_plus, beta_original=beta_original, **SMALL)
    row = last_logged_row(model, 200, tmp_path)
    expected = row["train/loss_original"] / (row["train/loss_original"] + row["train/loss_plus"])
    assert 0 < row["train/original_fraction"] < 1
    assert row["train/original_fraction"] == pytest.approx(expected, rel=0.3)  # a mean of ratios vs a ratio of means
