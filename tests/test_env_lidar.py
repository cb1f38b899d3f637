"""The analytic LiDAR scan and the LiDAR navigation dynamics."""

import gymnasium as gym
import numpy as np
import pytest

from sb3_gcslnf.envs import LidarNavEnv
from sb3_gcslnf.envs.lidar_nav import BACKWARD, FORWARD, STAY, TURN_LEFT, TURN_RIGHT, wrapped_angle_difference
from sb3_gcslnf.envs.lidar_scan import cast_rays

ENV = "sb3_gcslnf/LidarNav-v0"


@pytest.fixture
def env():
    env = LidarNavEnv()
    env.reset(seed=0)
    return env


def set_pose(env, x, y, heading_index):
    env.position, env.heading_index = np.array([x, y], float), heading_index


def test_cast_rays_in_an_empty_box():
    distances = cast_rays((2.0, 3.0), [0.0, np.pi / 2, np.pi, 3 * np.pi / 2, np.pi / 4], np.zeros((0, 4)), (0, 0, 10, 10))
    np.testing.assert_allclose(distances, [8.0, 7.0, 2.0, 3.0, 7.0 * np.sqrt(2)])


def test_cast_rays_stop_at_the_nearest_obstacle():
    obstacles = np.array([[4.0, 2.0, 5.0, 4.0], [6.0, 0.0, 7.0, 10.0]])
    distances = cast_rays((2.0, 3.0), [0.0, np.pi], obstacles, (0, 0, 10, 10))
    np.testing.assert_allclose(distances, [2.0, 2.0])


def test_beams_equal_the_analytic_distances_at_a_known_pose(env):
    # At (100, 95): the block (90, 110)-(170, 135) is 15 above; nothing else on the axes.
    set_pose(env, 100.0, 95.0, heading_index=0)
    scan = env._observation()["observation"]
    assert scan.shape == (64,) and scan.dtype == np.float32
    expected = {0: 100.0, 8: 15.0 * np.sqrt(2), 16: 15.0, 32: 100.0, 48: 95.0}  # beam index -> map units
    for beam, distance in expected.items():
        assert scan[beam] == pytest.approx(distance / 100.0, rel=1e-6), beam


def test_the_scan_is_relative_to_the_heading(env):
    set_pose(env, 100.0, 95.0, heading_index=0)
    east = env._observation()["observation"]
    set_pose(env, 100.0, 95.0, heading_index=1)
    north = env._observation()["observation"]
    np.testing.assert_allclose(north, np.roll(east, -16), rtol=1e-6)
    assert north[0] == pytest.approx(0.15)


def test_far_apart_poses_can_have_closer_scans_than_nearby_poses(env):
    def scan_distance(a, b):
        return float(np.linalg.norm(env.scan(np.array(a, float), 0.0) - env.scan(np.array(b, float), 0.0)))

    far = scan_distance((10.0, 160.0), (180.0, 170.0))  # 170 map units apart
    near = scan_distance((62.0, 112.0), (72.0, 112.0))  # one move apart, beside a block's corner
    assert far == pytest.approx(1.218, abs=1e-3)
    assert near == pytest.approx(3.300, abs=1e-3)
    assert far < near


def test_moves_turns_and_refused_moves(env):
    set_pose(env, 100.0, 95.0, heading_index=1)  # facing the block 15 above
    env.step(FORWARD)
    np.testing.assert_array_equal(env.position, [100.0, 105.0])
    env.step(FORWARD)  # would end at y = 115, inside the block: refused
    np.testing.assert_array_equal(env.position, [100.0, 105.0])
    env.step(BACKWARD)
    np.testing.assert_array_equal(env.position, [100.0, 95.0])
    env.step(TURN_RIGHT)
    assert env.heading_index == 0
    env.step(TURN_LEFT)
    env.step(TURN_LEFT)
    assert env.heading == pytest.approx(np.pi)
    env.step(STAY)
    np.testing.assert_array_equal(env.position, [100.0, 95.0])


def test_moves_through_a_thin_obstacle_or_off_the_map_are_refused():
    env = LidarNavEnv(obstacles=[(104.0, 0.0, 106.0, 200.0)])  # a wall thinner than one move
    env.reset(seed=0)
    set_pose(env, 100.0, 50.0, heading_index=0)
    env.step(FORWARD)
    np.testing.assert_array_equal(env.position, [100.0, 50.0])
    set_pose(env, 5.0, 50.0, heading_index=0)
    env.step(BACKWARD)  # would reach x = -5
    np.testing.assert_array_equal(env.position, [5.0, 50.0])


def test_the_registered_reading_starts_at_the_centre_facing_heading_0_with_goals_of_any_heading():
    env = gym.make(ENV).unwrapped
    assert (env.start, env.goal_heading_reading, env.position_unit) == ("center", "uniform", 100.0)
    for seed in range(3):
        env.reset(seed=seed)
        assert env.position.tolist() == [100.0, 100.0] and env.heading_index == 0
        assert env.is_free(env.goal_position) and env.goal_heading % (np.pi / 2) != 0


def test_uniform_starts_and_quarter_goal_headings_sample_free_poses_with_right_angle_headings_and_goal_scans():
    env = LidarNavEnv(start="uniform", goal_heading="quarter")
    headings = []
    for seed in range(200):
        obs, _ = env.reset(seed=seed)
        assert env.is_free(env.position) and env.is_free(env.goal_position)
        headings += [env.heading_index, env.goal_heading_index]
        np.testing.assert_array_equal(obs["desired_goal"], env.scan(env.goal_position, env.heading_of(env.goal_heading_index)))
    counts = np.bincount(headings, minlength=4)
    assert counts.min() > 70  # about 100 each of the four headings


def test_info_reports_physical_distances(env):
    set_pose(env, 100.0, 95.0, heading_index=0)
    env.goal_position, env.goal_heading_index = np.array([130.0, 135.0]), 3
    info = env._info()
    assert info["position_distance"] == pytest.approx(0.5)  # 50 map units / half the side, 100
    assert info["orientation_distance"] == pytest.approx(np.pi / 2)
    assert wrapped_angle_difference(0.1, 2 * np.pi - 0.1) == pytest.approx(0.2)


def test_the_start_reading_center_starts_at_the_centre_and_meets_the_same_goals():
    uniform, center = gym.make(ENV, start="uniform").unwrapped, gym.make(ENV).unwrapped
    for seed in range(5):
        a, b = uniform.reset(seed=seed)[0], center.reset(seed=seed)[0]
        np.testing.assert_array_equal(a["desired_goal"], b["desired_goal"])
        assert center.position.tolist() == [100.0, 100.0] and center.heading_index == 0


def test_the_goal_heading_reading_uniform_draws_continuous_angles_the_scan_and_metric_follow():
    env = gym.make(ENV).unwrapped
    angles = []
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        angles.append(env.goal_heading)
        np.testing.assert_allclose(obs["desired_goal"], env.scan(env.goal_position, env.goal_heading))
        assert env._extra_distances()["orientation_distance"] == pytest.approx(
            float(np.abs((env.heading - env.goal_heading + np.pi) % (2 * np.pi) - np.pi))
        )
    assert len({round(angle / (np.pi / 2), 6) % 1 for angle in angles}) > 10  # not quarter turns
    assert 0 <= env.goal_heading_index < 4


def test_the_range_limit_caps_every_beam():
    env = gym.make(ENV, max_range=40.0).unwrapped
    obs, _ = env.reset(seed=0)
    assert obs["observation"].max() <= 0.4 + 1e-6 and env.observation_space["observation"].high.max() == pytest.approx(0.4)
    with pytest.raises(ValueError, match="max_range"):
        gym.make(ENV, max_range=0.0)
    with pytest.raises(ValueError, match="start must be one of"):
        gym.make(ENV, start="corner")


def test_the_position_unit_changes_what_info_reports_and_nothing_else():
    """The map's side as the unit: the same episode, the same scans, half the error in half-sides (the default)."""
    half, side = gym.make(ENV), gym.make(ENV, position_unit=200.0)
    (obs_half, _), (obs_side, _) = half.reset(seed=3), side.reset(seed=3)
    for action in [0, 0, 3, 0, 1, 2, 0]:
        obs_half, _, _, _, info_half = half.step(action)
        obs_side, _, _, _, info_side = side.step(action)
        for key in obs_half:
            np.testing.assert_array_equal(obs_half[key], obs_side[key])
        assert info_side["position_distance"] == pytest.approx(info_half["position_distance"] / 2)
        assert info_side["orientation_distance"] == info_half["orientation_distance"]
        assert info_side["is_success"] == info_half["is_success"]
    with pytest.raises(ValueError, match="position_unit must be positive"):
        gym.make(ENV, position_unit=-1.0)


def test_the_pose_reading_observes_the_true_pose_and_moves_as_the_scan_reading():
    pose, scan = gym.make(ENV, observation="pose").unwrapped, gym.make(ENV).unwrapped
    (obs, _), _ = pose.reset(seed=4), scan.reset(seed=4)
    for action in [FORWARD, TURN_LEFT, FORWARD, FORWARD, TURN_RIGHT, BACKWARD]:
        obs, _, _, _, info = pose.step(action)
        _, _, _, _, scan_info = scan.step(action)
        x, y = pose.position / pose.length_scale
        np.testing.assert_allclose(obs["observation"], [x, y, np.cos(pose.heading), np.sin(pose.heading)], atol=1e-6)
        np.testing.assert_array_equal(obs["observation"], obs["achieved_goal"])
        assert pose.observation_space.contains(obs) and info["position_distance"] == scan_info["position_distance"]
    goal = [*(pose.goal_position / pose.length_scale), np.cos(pose.goal_heading), np.sin(pose.goal_heading)]
    np.testing.assert_allclose(obs["desired_goal"], goal, atol=1e-6)
    with pytest.raises(ValueError, match="observation must be one of 'scan', 'pose', got 'image'"):
        gym.make(ENV, observation="image")
