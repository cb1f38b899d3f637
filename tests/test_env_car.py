"""The car point mass: gas / brake integration, speed limit, border and walls."""

import numpy as np
import pytest

from sb3_gcslnf.envs import CarFourRoomEnv, CarPointMassEnv
from sb3_gcslnf.envs.car import car_pd

GAS_X = np.array([1.0, 0.0, -1.0, 0.0])  # full gas in x, no brake in x; y pedals half each
BRAKE_X = np.array([-1.0, 0.0, 1.0, 0.0])
COAST = np.zeros(4)


def start(env_class=CarPointMassEnv, position=(0.0, 0.0), velocity=(0.0, 0.0), **kwargs):
    env = env_class(**kwargs)
    env.reset(seed=0)
    env.position, env.velocity = np.array(position, float), np.array(velocity, float)
    return env


def test_gas_integrates_into_velocity_then_position():
    env = start(position=(-0.5, 0.2))
    for k in range(1, 6):
        obs, *_ = env.step(GAS_X)
        # v_k = a dt k = 0.1 k ; x_k = x_0 + dt * sum v = -0.5 + 0.01 k (k + 1) / 2
        np.testing.assert_allclose(obs["observation"], [-0.5 + 0.005 * k * (k + 1), 0.2, 0.1 * k, 0.0], atol=1e-6)


def test_brake_decelerates_and_coasting_keeps_the_velocity():
    env = start(velocity=(0.5, -0.3))
    env.step(BRAKE_X)
    np.testing.assert_allclose(env.velocity, [0.4, -0.3])
    np.testing.assert_allclose(env.position, [0.04, -0.03])
    env.step(COAST)
    np.testing.assert_allclose(env.velocity, [0.4, -0.3])
    env.step(np.ones(4))  # full gas and full brake cancel
    np.testing.assert_allclose(env.velocity, [0.4, -0.3])
    env.step(np.array([0.0, -1.0, 0.0, 0.0]))  # brake half, gas none in y
    np.testing.assert_allclose(env.velocity, [0.4, -0.35])


def test_acceleration_rule_and_action_clipping():
    env = CarPointMassEnv(max_accel=2.0)
    np.testing.assert_allclose(env.acceleration([1, -1, -1, 1]), [2.0, -2.0])
    np.testing.assert_allclose(env.acceleration([0.5, 0.0, 0.0, 0.5]), [0.5, -0.5])
    np.testing.assert_allclose(env.acceleration([3, 0, -3, 0]), [2.0, 0.0])


def test_the_stopping_brake_slows_towards_rest_without_reversing():
    env = start(velocity=(0.5, -0.03), brake="stop")
    env.step(np.array([0.0, 0.0, 1.0, 1.0]))  # no gas, full brake: 0.1 off each axis's speed, y stops at 0
    np.testing.assert_allclose(env.velocity, [0.4, 0.0])
    env.step(np.array([-1.0, 1.0, -1.0, -1.0]))  # signed gas, brake released
    np.testing.assert_allclose(env.velocity, [0.3, 0.1])
    env.step(np.array([0.0, 0.0, -1.0, 0.0]))  # the zero gas coasts in x; half brake takes 0.05 off y
    np.testing.assert_allclose(env.velocity, [0.3, 0.05])


def test_an_unknown_brake_is_refused():
    with pytest.raises(ValueError, match="brake must be one of"):
        CarPointMassEnv(brake="abs")


def test_speed_is_clipped_and_the_car_stays_on_the_map():
    env = start(position=(-0.9, -0.9))
    for _ in range(60):
        obs, *_ = env.step(np.array([1.0, 1.0, -1.0, -1.0]))
        assert env.observation_space["observation"].contains(obs["observation"])
        assert np.all(np.abs(env.velocity) <= 1.0)
    np.testing.assert_allclose(env.position, [1.0, 1.0])
    np.testing.assert_allclose(env.velocity, [0.0, 0.0])  # the border stopped both axes


def test_a_car_hitting_a_four_room_wall_stops_where_it_was():
    env = start(CarFourRoomEnv, position=(-0.05, 0.3), velocity=(1.0, 0.0))
    env.step(COAST)  # would reach x = 0.05 across the x = 0 wall at y = 0.3
    np.testing.assert_allclose(env.position, [-0.05, 0.3])
    np.testing.assert_allclose(env.velocity, [0.0, 0.0])


def test_a_car_passes_a_four_room_doorway():
    env = start(CarFourRoomEnv, position=(-0.05, 0.6), velocity=(1.0, 0.0))
    env.step(COAST)
    np.testing.assert_allclose(env.position, [0.05, 0.6])
    np.testing.assert_allclose(env.velocity, [1.0, 0.0])
    assert env.bound == pytest.approx(1.2)


def test_goal_has_zero_velocity_and_info_splits_the_distance():
    env = start(position=(0.3, 0.0), velocity=(0.0, 0.4))
    env.goal = np.array([0.0, 0.4])
    obs = env._observation()
    np.testing.assert_array_equal(obs["desired_goal"][2:], [0.0, 0.0])
    info = env._info()
    assert info["position_distance"] == pytest.approx(0.5)
    assert info["velocity_distance"] == pytest.approx(0.4)
    assert info["distance"] == pytest.approx(np.sqrt(0.25 + 0.16), rel=1e-6)


@pytest.mark.parametrize("brake", CarPointMassEnv.BRAKES)
def test_the_pd_controller_parks_at_the_goal_under_either_brake(brake):
    env = CarPointMassEnv(brake=brake)
    for episode in range(5):
        obs, _ = env.reset(seed=episode)
        for _ in range(50):
            obs, _, _, _, info = env.step(car_pd(env, obs))
        assert info["position_distance"] < 0.02 and info["velocity_distance"] < 0.02
