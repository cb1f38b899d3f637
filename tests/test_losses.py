"""Each loss against a hand computation on a tiny batch (plain Python floats, no torch maths)."""

import math

import pytest
import torch as th

from sb3_gcslnf.distances.learned import contrastive_distance_loss
from sb3_gcslnf.gcslnf.losses import actor_loss, feedback_loss, loss_original, loss_plus


def sigmoid(x: float) -> float:
    return 1.0 / (1.0 + math.exp(-x))


def bce(q: float, y: float) -> float:
    """H(x, y) = -y log x - (1 - y) log(1 - x), as in the paper."""
    return -y * math.log(q) - (1 - y) * math.log(1 - q)


LOGITS = [[0.5, -1.0, 2.0], [-0.3, 0.8, 0.1]]


def test_loss_plus_discrete_eq2():
    alpha, actions = 0.2, [2, 0]
    expected = sum(
        bce(sigmoid(row[a]), 1) + alpha * sum(bce(sigmoid(x), 0) for x in row) for row, a in zip(LOGITS, actions, strict=True)
    ) / len(LOGITS)
    logits = th.tensor(LOGITS)
    taken = logits.gather(1, th.tensor(actions)[:, None]).squeeze(1)
    assert loss_plus(taken, logits, alpha).item() == pytest.approx(expected, rel=1e-6)  # every action a negative


def test_loss_plus_continuous_eq10():
    alpha, taken, policy = 0.2, [0.4, -1.2], [1.5, -0.2]
    expected = sum(bce(sigmoid(t), 1) + alpha * bce(sigmoid(p), 0) for t, p in zip(taken, policy, strict=True)) / 2
    got = loss_plus(th.tensor(taken), th.tensor(policy)[:, None], alpha)  # the actor's action, the one negative
    assert got.item() == pytest.approx(expected, rel=1e-6)


def test_loss_original_eq4():
    gamma, taken, targets, remaining = 0.98, [0.3, -0.7, 2.0], [0.9, 0.1, 0.5], [1, 10, 50]
    expected = sum(gamma**r * bce(sigmoid(x), p) for x, p, r in zip(taken, targets, remaining, strict=True)) / 3
    got = loss_original(th.tensor(taken), th.tensor(targets), th.tensor(remaining), gamma)
    assert got.item() == pytest.approx(expected, rel=1e-6)


def test_feedback_loss_eq5():
    assert feedback_loss(th.tensor(0.5), th.tensor(2.0), 1.0, 0.25).item() == pytest.approx(0.5 + 0.25 * 2.0)


def test_contrastive_distance_loss_eq9_masks_missing_far_pairs():
    near, far, other, mask = [1.0, -0.5], [0.2, 3.0], [-2.0, 0.7], [1.0, 0.0]
    positive = sum(-math.log(sigmoid(x)) for x in near) / 2
    in_episode = -math.log(1 - sigmoid(far[0]))  # the second row has no far partner
    cross = sum(-math.log(1 - sigmoid(x)) for x in other) / 2
    got = contrastive_distance_loss(th.tensor(near), th.tensor(far), th.tensor(other), th.tensor(mask))
    assert got.item() == pytest.approx(positive + in_episode + cross, rel=1e-6)
    weighted = contrastive_distance_loss(*(th.tensor(v) for v in (near, far, other, mask)), weights=(2.0, 0.5, 0.0))
    assert weighted.item() == pytest.approx(2 * positive + 0.5 * in_episode, rel=1e-6)


def test_actor_loss_eq11():
    logits = [0.0, 1.0, -2.0]
    expected = -sum(sigmoid(x) for x in logits) / 3
    assert actor_loss(th.tensor(logits)).item() == pytest.approx(expected, rel=1e-6)
