"""Point-mass dynamics, the disc obstacle and the four-room walls."""

import numpy as np
import pytest

from sb3_gcslnf.envs import FourRoomEnv, FourRoomLayout, PointMassEnv, PointMassObstacleEnv, PusherEnv
from sb3_gcslnf.envs.point_mass import DOWN, LEFT, RIGHT, STAY, UP


def place(env, position):
    """Put the moving point (agent or end effector) at ``position``."""
    if isinstance(env, PusherEnv):
        env.ee, env.puck = np.array(position, float), np.array([0.3, -0.3])
    else:
        env.position = np.array(position, float)


def moving_point(env):
    return env.ee if isinstance(env, PusherEnv) else env.position


@pytest.mark.parametrize("env_class", [PointMassEnv, PointMassObstacleEnv, FourRoomEnv, PusherEnv])
def test_a_move_is_step_0_05_plus_gaussian_noise_0_01(env_class):
    env = env_class()
    env.reset(seed=0)
    start = np.array([-0.4, 0.4])  # clear of walls, disc, puck and border
    displacements = []
    for _ in range(2000):
        place(env, start)
        env.step(RIGHT)
        displacements.append(moving_point(env) - start)
    displacements = np.array(displacements)
    np.testing.assert_allclose(displacements.mean(axis=0), [0.05, 0.0], atol=0.0015)
    np.testing.assert_allclose(displacements.std(axis=0), [0.01, 0.01], atol=0.001)


@pytest.mark.parametrize(
    "action, direction", [(UP, (0, 1)), (DOWN, (0, -1)), (LEFT, (-1, 0)), (RIGHT, (1, 0)), (STAY, (0, 0))]
)
def test_the_five_moves_without_noise(action, direction):
    env = PointMassEnv(noise_std=0.0)
    env.reset(seed=0)
    env.position = np.array([0.1, -0.2])
    obs, *_ = env.step(action)
    np.testing.assert_allclose(obs["observation"], np.array([0.1, -0.2]) + 0.05 * np.array(direction), atol=1e-7)


def test_a_move_ending_in_the_disc_is_refused():
    env = PointMassObstacleEnv(noise_std=0.0)
    env.reset(seed=0)
    env.position = np.array([-0.42, 0.0])
    env.step(RIGHT)  # would end at x = -0.37, inside the disc of radius 0.4
    np.testing.assert_array_equal(env.position, [-0.42, 0.0])
    env.step(LEFT)
    np.testing.assert_allclose(env.position, [-0.47, 0.0])


def test_a_move_whose_segment_crosses_the_disc_is_refused():
    env = PointMassObstacleEnv(noise_std=0.0)
    env.reset(seed=0)
    start, end = np.array([-0.025, 0.3995]), np.array([0.025, 0.3995])
    assert env.is_free(start) and env.is_free(end)  # both ends outside, the middle inside
    env.position = start.copy()
    env.step(RIGHT)
    np.testing.assert_array_equal(env.position, start)
    env.position = np.array([-0.025, 0.41])  # passing just above the disc is fine
    env.step(RIGHT)
    np.testing.assert_allclose(env.position, [0.025, 0.41])


def test_obstacle_starts_and_goals_lie_outside_the_disc():
    env = PointMassObstacleEnv()
    for seed in range(300):
        env.reset(seed=seed)
        assert np.linalg.norm(env.position) > 0.4 and np.linalg.norm(env.goal) > 0.4


@pytest.mark.parametrize(
    "start, action, end",
    [
        ((-0.02, 0.6), RIGHT, (0.03, 0.6)),  # doorway in x = 0, upper half
        ((0.02, -0.6), LEFT, (-0.03, -0.6)),  # doorway in x = 0, lower half
        ((0.6, 0.02), DOWN, (0.6, -0.03)),  # doorway in y = 0, right half
        ((-0.6, -0.02), UP, (-0.6, 0.03)),  # doorway in y = 0, left half
        ((-0.02, 0.79), RIGHT, (0.03, 0.79)),  # inside the doorway's edge
    ],
)
def test_moves_through_doorways_pass(start, action, end):
    env = FourRoomEnv(noise_std=0.0)
    env.reset(seed=0)
    env.position = np.array(start)
    env.step(action)
    np.testing.assert_allclose(env.position, end, atol=1e-12)


@pytest.mark.parametrize(
    "start, action",
    [
        ((-0.02, 0.3), RIGHT),  # x = 0 wall between centre and doorway
        ((-0.02, 0.85), RIGHT),  # just beyond the doorway's edge at 0.8
        ((-0.02, -1.0), RIGHT),  # x = 0 wall near the border
        ((0.3, 0.02), DOWN),  # y = 0 wall
        ((-1.1, -0.02), UP),
        ((0.02, 0.02), LEFT),  # the centre cross is solid
    ],
)
def test_moves_through_walls_are_refused(start, action):
    env = FourRoomEnv(noise_std=0.0)
    env.reset(seed=0)
    env.position = np.array(start)
    env.step(action)
    np.testing.assert_array_equal(env.position, start)


def test_four_room_doorways_are_width_0_4_centred_at_plus_minus_0_6():
    layout = FourRoomLayout()
    offsets = np.linspace(-1.2, 1.2, 2401)  # 0.001 spacing
    open_offsets = offsets[[layout.in_doorway(offset) for offset in offsets]]
    lower, upper = open_offsets[open_offsets < 0], open_offsets[open_offsets > 0]
    np.testing.assert_allclose([lower.min(), lower.max(), upper.min(), upper.max()], [-0.8, -0.4, 0.4, 0.8], atol=1.5e-3)
    env = FourRoomEnv()
    assert env.bound == 1.2 and env.observation_space["observation"].high[0] == pytest.approx(1.2)


def test_four_room_random_walks_never_cross_a_wall_outside_a_doorway():
    env = FourRoomEnv(step_size=0.2)  # long steps make crossings frequent
    layout = env.layout
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    crossings = 0
    for _ in range(3000):
        before = env.position.copy()
        env.step(int(rng.integers(5)))
        after = env.position
        if layout.room_of(before) != layout.room_of(after):
            crossings += 1
            for axis in (0, 1):
                if (before[axis] < 0) != (after[axis] < 0):
                    crossing = before + before[axis] / (before[axis] - after[axis]) * (after - before)
                    assert layout.in_doorway(crossing[1 - axis])
    assert crossings > 10


@pytest.mark.parametrize(
    ("start", "goal", "route"),
    [
        ((0.5, 0.5), (0.9, 0.9), "free"),  # far from the disc
        ((-0.8, -0.3), (0.3, 0.8), "axis"),  # the line y = x + 0.5 passes 0.35 from the centre; y first misses
        ((-0.8, 0.0), (0.8, 0.0), "detour"),  # straight through the centre: both axis-first paths are that line
        ((-0.6, -0.6), (0.6, 0.6), "axis"),  # the diagonal is blocked, both L-shaped paths run 0.6 away
        ((-0.8, 0.3), (0.3, -0.8), "axis"),  # the line passes 0.35 away; x first crosses at y = 0.3, y first misses
    ],
)
def test_the_obstacles_route_says_how_the_disc_bears_on_start_and_goal(start, goal, route):
    assert PointMassObstacleEnv().route_of(np.array(start), np.array(goal)) == route


def test_every_obstacle_info_carries_the_route_of_its_episode():
    env = PointMassObstacleEnv()
    for seed in range(40):
        _, info = env.reset(seed=seed)
        start, goal = env.position.copy(), env.goal.copy()
        infos = [info, *(env.step(env.action_space.sample())[-1] for _ in range(3))]
        assert {i["route"] for i in infos} == {env.route_of(start, goal)}
