"""The training instruments and the shortest paths of the envs with a known geometry."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from gcslnf_reproduction.instruments.diagnostics import GoalDiagnostics
from tests.algorithm_checks import small_model


def shortest(env_id: str, a, b) -> np.ndarray:
    return gym.make(env_id).unwrapped.shortest_path_lengths(np.array(a, float), np.array(b, float))


def test_point_mass_paths_are_straight_lines():
    np.testing.assert_allclose(shortest("sb3_gcslnf/PointMass-v0", [[0, 0], [1, 1]], [[0.3, 0.4], [1, 1]]), [0.5, 0])


def test_obstacle_paths_clear_the_disc_or_wrap_around_it():
    r = 0.4
    around = 2 * math.sqrt(1 - r**2) + r * (math.pi - 2 * math.acos(r))  # (-1, 0) to (1, 0): tangents and arc
    lengths = shortest("sb3_gcslnf/PointMassObstacle-v0", [[-1, 0], [-1, 0.5], [-0.5, -0.9]], [[1, 0], [1, 0.5], [0.5, -0.9]])
    np.testing.assert_allclose(lengths, [around, 2.0, 1.0], rtol=1e-6)


def test_four_room_paths_go_through_the_doorways():
    a = [[-0.6, -0.6], [-0.6, -0.6], [-0.5, -0.6], [-0.6, -0.2]]
    b = [[-0.2, -0.6], [0.6, -0.6], [-0.5, 0.6], [0.6, -0.2]]
    lengths = shortest("sb3_gcslnf/FourRoom-v0", a, b)
    door_edge = math.hypot(0.6, 0.2 - 0.4) * 2  # through the doorway's upper edge (0, -0.4), both halves alike
    np.testing.assert_allclose(lengths[:3], [0.4, 1.2, 1.2])  # one room; straight through a door; through a door
    assert lengths[3] == pytest.approx(door_edge, rel=1e-6)
    opposite = shortest("sb3_gcslnf/FourRoom-v0", [[-0.6, -0.6]], [[0.6, 0.6]])[0]
    assert math.hypot(1.2, 1.2) < opposite < 1.2 + 1.2  # two doors: longer than the diagonal, shorter than the walls


def test_diagnostics_record_success_actions_targets_and_rank_correlation():
    callback = GoalDiagnostics("sb3_gcslnf/FourRoom-v0", eval_freq=150, n_episodes=3, n_probes=64)
    small_model("gcslnf", env=gym.make("sb3_gcslnf/FourRoom-v0")).learn(300, callback=callback)
    first, second = callback.history
    assert [first["steps"], second["steps"]] == [150, 300]
    assert sum(second[f"action_share_{a}"] for a in range(5)) == pytest.approx(1.0)
    assert 0 <= second["action_changed"] <= 1 and "action_changed" not in first
    assert 0 <= second["target_far"] <= 1 and 0 <= second["near_share"] <= 1
    assert -1 <= second["distance_rank_correlation"] <= 1 and 0 <= second["success_rate"] <= 1
    assert second["score_margin"] >= 0
    observation, _ = callback.model.policy.obs_to_tensor(callback.probes)
    with th.no_grad():
        logits = callback.model.policy.action_scores(observation).sort(dim=1, descending=True).values.numpy()
    now = callback.extras()  # the model has trained on after the last record: measure it again, by hand too
    assert now["greedy_score"] == pytest.approx(float(np.median(logits[:, 0])), rel=1e-5)  # Q's logits on the probes
    assert now["score_margin"] == pytest.approx(float(np.median(logits[:, 0] - logits[:, 1])), rel=1e-5)


def test_diagnostics_of_a_model_without_a_distance_skip_its_parts():
    callback = GoalDiagnostics("sb3_gcslnf/PointMass-v0", eval_freq=120, n_episodes=2, n_probes=16)
    small_model("gcsl").learn(120, callback=callback)
    assert "target_far" not in callback.history[0] and "distance_rank_correlation" not in callback.history[0]
    assert "action_share_0" in callback.history[0]


def test_the_proximity_map_covers_the_free_map_and_peaks_where_the_distance_does():
    from gcslnf_reproduction.instruments.heatmaps import plot_proximity_map, proximity_map

    model = small_model("gcslnf", env=gym.make("sb3_gcslnf/PointMassObstacle-v0")).learn(200)
    env = gym.make("sb3_gcslnf/PointMassObstacle-v0").unwrapped
    values = proximity_map(model, env, reference=(-0.7, -0.7), resolution=20)
    assert values.shape == (20, 20) and np.isnan(values[10, 10])  # the disc at the centre is blank
    free = values[~np.isnan(values)]
    assert np.all((free >= 0) & (free <= 1)) and len(free) > 300
    expected = model.predict_proximity(np.array([[-1 + 0.05, 1 - 0.05]], np.float32), np.array([[-0.7, -0.7]], np.float32))
    assert values[0, 0] == pytest.approx(float(expected[0]), rel=1e-5)  # row 0 is the top of the map
    assert plot_proximity_map(model, env, reference=(-0.7, -0.7), resolution=10).images
    lidar = gym.make("sb3_gcslnf/LidarNav-v0").unwrapped
    lidar_model = small_model("gcslnf", env=gym.make("sb3_gcslnf/LidarNav-v0")).learn(110)
    assert proximity_map(lidar_model, lidar, reference=(100, 100), resolution=8, heading_index=1).shape == (8, 8)


def test_the_saturation_of_a_box_actor_is_recorded_for_any_algorithm():
    from sb3_gcslnf import make_her_ddpg

    env_id = "sb3_gcslnf/CarPointMass-v0"
    model = make_her_ddpg(gym.make(env_id, reward_type="l2"), seed=0)
    diagnostics = GoalDiagnostics(env_id, n_probes=32)
    diagnostics.init_callback(model)
    with th.no_grad():  # push the actor's last layer far out: every component at a bound
        model.policy.actor.mu[-2].bias.fill_(50.0)
    assert diagnostics.extras() == {"action_saturation": 1.0}
