"""The paper's alternative distances (section 6.2, Table 2) inside GCSLNF: SimCLR-TT and successor representation."""

from __future__ import annotations

import functools
import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_gcslnf import GCSLNF
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.distances import DISTANCES as REGISTERED_DISTANCES
from sb3_gcslnf.distances.simclr_tt import SimCLRTTDistance, nt_xent_loss
from sb3_gcslnf.distances.successor import SuccessorBatch, SuccessorDistance, successor_td_target
from tests.test_episode_buffer import ACTION_SPACE, OBSERVATION_SPACE, TaggedFill, _ids_and_steps

POINT_MASS = "sb3_gcslnf/PointMass-v0"
DISTANCES = [SimCLRTTDistance, SuccessorDistance]


def small_model(distance_class, seed: int = 0, **distance_kwargs) -> GCSLNF:
    return GCSLNF(
        "MultiInputPolicy",
        POINT_MASS,
        seed=seed,
        batch_size=32,
        policy_kwargs=dict(net_arch=[32, 32]),
        distance_class=distance_class,
        distance_kwargs=dict(net_arch=[32, 32], **distance_kwargs),
    )


def parameters(model: GCSLNF) -> list[np.ndarray]:
    tensors = [*model.policy.parameters(), *model.distance.parameters(), *model.distance.buffers()]
    return [t.detach().cpu().numpy().copy() for t in tensors]


def goals(n: int = 10, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    x = np.random.default_rng(seed).uniform(-1, 1, size=(2, n, 2)).astype(np.float32)
    return x[0], x[1]


@functools.cache
def trained_model(distance_class) -> GCSLNF:
    return small_model(distance_class).learn(200)


@pytest.fixture(params=DISTANCES, ids=lambda cls: cls.__name__)
def trained(request) -> GCSLNF:
    return trained_model(request.param)


def cosine(u: list[float], v: list[float]) -> float:
    return sum(a * b for a, b in zip(u, v, strict=True)) / math.sqrt(sum(a * a for a in u) * sum(b * b for b in v))


def test_nt_xent_on_two_pairs_by_hand():
    anchors, positives, temperature = [[1.0, 0.0], [0.0, 2.0]], [[1.0, 1.0], [-1.0, 3.0]], 0.5
    views = anchors + positives
    partner = [2, 3, 0, 1]
    expected = 0.0
    for k, view in enumerate(views):
        scores = {m: math.exp(cosine(view, other) / temperature) for m, other in enumerate(views) if m != k}
        expected -= math.log(scores[partner[k]] / sum(scores.values()))
    loss = nt_xent_loss(th.tensor(anchors), th.tensor(positives), temperature)
    assert loss.item() == pytest.approx(expected / 4, rel=1e-6)


def test_simclr_proximity_is_half_one_plus_cosine():
    distance = SimCLRTTDistance(2, lambda _: 1e-3, net_arch=[8])
    x, x_prime = (th.as_tensor(g) for g in goals(5))
    with th.no_grad():
        z, z_prime = distance.embed(x).tolist(), distance.embed(x_prime).tolist()
        proximity = distance.proximity(x, x_prime).tolist()
        assert distance.proximity(x, x).numpy() == pytest.approx(1.0)
    assert proximity == pytest.approx([(1 + cosine(a, b)) / 2 for a, b in zip(z, z_prime, strict=True)], rel=1e-5)


def test_successor_td_target_by_hand():
    same, bootstrap = th.tensor([True, False, False]), th.tensor([1.0, 1.0, 0.0])
    target = successor_td_target(same, bootstrap, th.tensor([2.0, 0.5, 3.0]), 0.9)
    assert target.tolist() == pytest.approx([1 + 0.9 * 2.0, 0.9 * 0.5, 0.0])


def test_successor_loss_regresses_on_the_td_target_and_sets_the_quantile():
    distance = SuccessorDistance(2, lambda _: 1e-3, gamma=0.8, net_arch=[8])
    state, next_state, other = [0.1, 0.2], [0.15, 0.2], [-0.5, 0.7]
    batch = SuccessorBatch(
        states=th.tensor([state, state]),
        next_states=th.tensor([next_state, next_state]),
        queries=th.tensor([state, other]),  # itself (indicator 1), another state (indicator 0)
        bootstrap=th.tensor([1.0, 1.0]),
    )
    with th.no_grad():
        value = distance.occupancy(batch.states, batch.queries).tolist()
        next_value = distance.occupancy(batch.next_states, batch.queries).tolist()  # target net = net at init
    expected = ((value[0] - (1 + 0.8 * next_value[0])) ** 2 + (value[1] - 0.8 * next_value[1]) ** 2) / 2
    assert distance.loss(batch).item() == pytest.approx(expected, rel=1e-5)
    assert distance.m_hat.item() == pytest.approx(max(np.quantile(value, 0.95), 1e-6), rel=1e-5)


def test_successor_batch_queries_the_state_itself_its_episode_and_the_buffer():
    trained = trained_model(SuccessorDistance)
    batch = trained.distance.sample(trained.replay_buffer, 30)
    assert {key: tuple(value.shape) for key, value in batch._asdict().items()} == {
        "states": (30, 2),
        "next_states": (30, 2),
        "queries": (30, 2),
        "bootstrap": (30,),
    }
    th.testing.assert_close(batch.queries[:10], batch.states[:10])
    assert th.all(batch.bootstrap == 1)  # point-mass episodes end by time limit only
    assert th.all((batch.next_states - batch.states).norm(dim=1) < 0.2)  # one step of 0.05 plus noise


def test_proximity_is_in_unit_interval_with_one_value_per_pair(trained):
    x, x_prime = goals(10)
    proximity = trained.predict_proximity(x, x_prime)
    assert proximity.shape == (10,) and np.all((proximity >= 0) & (proximity <= 1))
    assert proximity.dtype == np.float32


@pytest.mark.parametrize("with_env", [True, False])
def test_gcslnf_save_load_round_trip(trained, tmp_path, with_env):
    trained.save(tmp_path / "model")
    loaded = GCSLNF.load(tmp_path / "model", env=gym.make(POINT_MASS) if with_env else None)
    assert type(loaded.distance) is type(trained.distance)
    for a, b in zip(parameters(trained), parameters(loaded), strict=True):
        np.testing.assert_array_equal(a, b)
    x, x_prime = goals()
    np.testing.assert_array_equal(trained.predict_proximity(x, x_prime), loaded.predict_proximity(x, x_prime))
    obs = {"observation": x, "achieved_goal": x, "desired_goal": x_prime}
    actions = (m.predict(obs, deterministic=True)[0] for m in (trained, loaded))
    np.testing.assert_array_equal(*actions)
    saved, restored = (m.distance.optimizer.state_dict()["state"] for m in (trained, loaded))
    assert saved.keys() == restored.keys() and len(saved) > 0
    for key in saved:
        th.testing.assert_close(saved[key]["exp_avg"], restored[key]["exp_avg"])


@pytest.mark.parametrize("distance_class", DISTANCES, ids=lambda cls: cls.__name__)
def test_same_seed_gives_identical_parameters(distance_class):
    first, second = small_model(distance_class, seed=3).learn(130), small_model(distance_class, seed=3).learn(130)
    for a, b in zip(parameters(first), parameters(second), strict=True):
        np.testing.assert_array_equal(a, b)


def test_successor_target_network_follows_slowly_and_is_not_optimised():
    distance = trained_model(SuccessorDistance).distance
    online, target = (th.cat([p.flatten() for p in net.parameters()]) for net in (distance.net, distance.target_net))
    assert not th.equal(online, target)
    optimised = {id(p) for group in distance.optimizer.param_groups for p in group["params"] if p.requires_grad}
    assert optimised == {id(p) for p in distance.net.parameters()}


def test_distances_are_named_in_the_registry():
    model = small_model("successor")
    assert isinstance(model.distance, SuccessorDistance) and REGISTERED_DISTANCES["successor"] is SuccessorDistance
    with pytest.raises(ValueError, match="unknown distance 'euclid'; registered: learned, simclr_tt, successor"):
        small_model("euclid")
    with pytest.raises(ValueError, match="GoalDistance subclass"):
        small_model(th.nn.Linear)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="temperature"):
        SimCLRTTDistance(2, lambda _: 1e-3, temperature=0.0)
    with pytest.raises(ValueError, match="gamma"):
        SuccessorDistance(2, lambda _: 1e-3, gamma=1.0)


def test_the_successor_distance_samples_consecutive_states_of_one_episode():
    fill = TaggedFill(EpisodeReplayBuffer(100, OBSERVATION_SPACE, ACTION_SPACE, device="cpu"), [[6]])
    fill.add(30)
    batch = SuccessorDistance(2, lambda _: 1e-3).sample(fill.buffer, 15)
    episode, step = _ids_and_steps(batch.states)
    next_episode, next_step = _ids_and_steps(batch.next_states)
    np.testing.assert_array_equal(next_episode, episode)
    np.testing.assert_array_equal(next_step, step + 1)
    same_episode, _ = _ids_and_steps(batch.queries[5:10])
    np.testing.assert_array_equal(same_episode, episode[5:10])  # the second third: a state of the row's own episode
