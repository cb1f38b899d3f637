"""The pushing contact rule."""

import numpy as np
import pytest

from sb3_gcslnf.envs import PusherEnv
from sb3_gcslnf.envs.point_mass import DOWN, LEFT, RIGHT, UP


@pytest.fixture
def env():
    env = PusherEnv(noise_std=0.0)
    env.reset(seed=0)
    return env


def set_state(env, ee, puck):
    env.ee, env.puck = np.array(ee, float), np.array(puck, float)


def test_moving_into_the_puck_pushes_it_along(env):
    set_state(env, ee=(-0.12, 0.0), puck=(0.0, 0.0))
    obs, *_ = env.step(RIGHT)  # the move ends at x = -0.07, inside the puck's left half
    np.testing.assert_allclose(obs["observation"], [-0.07, 0.0, 0.05, 0.0], atol=1e-7)
    obs, *_ = env.step(RIGHT)
    np.testing.assert_allclose(obs["observation"], [-0.02, 0.0, 0.10, 0.0], atol=1e-7)


def test_moves_that_do_not_enter_the_puck_leave_it_in_place(env):
    set_state(env, ee=(-0.12, 0.0), puck=(0.0, 0.0))
    for action, ee in [(UP, (-0.12, 0.05)), (LEFT, (-0.17, 0.05)), (DOWN, (-0.17, 0.0))]:
        env.step(action)
        np.testing.assert_allclose(env.ee, ee, atol=1e-12)
        np.testing.assert_array_equal(env.puck, [0.0, 0.0])
    set_state(env, ee=(-0.16, 0.0), puck=(0.0, 0.0))
    env.step(RIGHT)  # ends at x = -0.11, just short of the puck's edge at -0.1
    np.testing.assert_array_equal(env.puck, [0.0, 0.0])


def test_a_puck_against_the_border_stops_and_so_does_the_pusher(env):
    set_state(env, ee=(0.28, 0.1), puck=(0.4, 0.1))  # puck's right edge on the border
    env.step(RIGHT)
    np.testing.assert_array_equal(env.puck, [0.4, 0.1])
    np.testing.assert_array_equal(env.ee, [0.28, 0.1])
    set_state(env, ee=(0.0, 0.21), puck=(0.0, 0.33))  # pushing up towards the border
    for puck_y, ee_y in [(0.38, 0.26), (0.40, 0.28), (0.40, 0.28)]:  # the second push is cut short
        env.step(UP)
        np.testing.assert_allclose([env.puck[1], env.ee[1]], [puck_y, ee_y], atol=1e-12)


def test_with_noise_the_puck_moves_only_when_pushed_and_never_contains_the_pusher():
    env = PusherEnv()
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    pushes = 0
    for step in range(4000):
        if step % 200 == 0:
            env.reset(seed=step)
        ee, puck = env.ee.copy(), env.puck.copy()
        env.step(int(rng.integers(5)))
        assert not env.touches_puck(env.ee)
        if not np.array_equal(env.puck, puck):
            pushes += 1
            # a push moves puck and end effector together, keeping the contact offset
            np.testing.assert_allclose(env.ee - env.puck, ee - puck, atol=1e-12)
            assert np.max(np.abs(env.ee - puck)) <= 0.1 + 0.1  # the pusher was touching
    assert pushes > 10


def test_info_reports_puck_and_end_effector_distances(env):
    set_state(env, ee=(0.3, 0.4), puck=(-0.2, 0.0))
    env.goal = np.array([0.0, 0.0, 0.1, 0.4])
    info = env._info()
    assert info["ee_distance"] == pytest.approx(0.5)
    assert info["puck_distance"] == pytest.approx(0.5)
    assert info["distance"] == pytest.approx(np.sqrt(0.5), rel=1e-6)


def test_starts_and_goals_keep_the_pusher_outside_a_puck_on_the_map():
    env = PusherEnv(goal_region=None)  # goals where starts are
    for seed in range(200):
        obs, _ = env.reset(seed=seed)
        for state in (obs["observation"], obs["desired_goal"]):
            assert np.max(np.abs(state[:2] - state[2:])) > 0.1
            assert np.all(np.abs(state[2:]) <= 0.4)


def test_the_puck_region_map_lets_starts_goals_and_pushes_reach_the_border():
    env = PusherEnv(puck_region="map")
    centres = []
    for seed in range(300):
        obs, _ = env.reset(seed=seed)
        centres += [obs["observation"][2:], obs["desired_goal"][2:]]
    assert np.abs(np.array(centres)).max() > 0.45 and np.abs(np.array(centres)).max() <= 0.5
    env = PusherEnv(noise_std=0.0, puck_region="map")
    env.reset(seed=0)
    set_state(env, ee=(0.33, 0.0), puck=(0.45, 0.0))
    obs, *_ = env.step(RIGHT)
    np.testing.assert_allclose(obs["observation"][2:], [0.5, 0.0], atol=1e-7)  # its centre stops at the border
    with pytest.raises(ValueError, match="puck_region must be one of"):
        PusherEnv(puck_region="corner")


def test_the_goals_spread_over_the_map_by_default_and_the_starts_do_not():
    env = PusherEnv()
    assert env.goal_region == "map"
    starts, goals = [], []
    for seed in range(300):
        obs, _ = env.reset(seed=seed)
        starts.append(obs["observation"][2:])
        goals.append(obs["desired_goal"][2:])
    assert np.abs(np.array(starts)).max() <= 0.4  # a whole puck on the map at the start
    assert np.abs(np.array(goals)).max() > 0.45 and np.abs(np.array(goals)).max() <= 0.5
    as_starts = PusherEnv(goal_region=None)  # the same starts, goals where the starts are
    np.testing.assert_array_equal(as_starts.reset(seed=3)[0]["observation"], env.reset(seed=3)[0]["observation"])
    with pytest.raises(ValueError, match="goal_region must be one of"):
        PusherEnv(goal_region="inside")


def test_an_end_effector_with_a_body_pushes_from_further_away():
    point, body = PusherEnv(noise_std=0.0), PusherEnv(noise_std=0.0, ee_size=0.06)
    for env in (point, body):
        env.reset(seed=0)
        set_state(env, ee=(-0.17, 0.0), puck=(0.0, 0.0))  # the move ends 0.12 from the centre: 0.02 short of the puck
    assert point.step(RIGHT)[0]["observation"][2] == 0.0
    assert body.step(RIGHT)[0]["observation"][2] == pytest.approx(0.05)  # the body's edge reaches 0.09 < 0.1
