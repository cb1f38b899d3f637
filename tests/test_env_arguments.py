"""Every env argument is checked when the env is built: NaN, infinite, out-of-range or mistyped numbers, unknown
strings and geometry that leaves no free space are refused with a ValueError that names the argument and its
value; no sampler of free positions loops forever; valid random arguments give finite observations inside the
observation space."""

from __future__ import annotations

import importlib.util
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.envs.registration import load_env_creator
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import ENVIRONMENTS, FourRoomLayout, PointMassEnv
from sb3_gcslnf.envs.arguments import SAMPLING_TRIES

NAN, INF = math.nan, math.inf
POINT_MASS, OBSTACLE, FOUR_ROOM = "sb3_gcslnf/PointMass-v0", "sb3_gcslnf/PointMassObstacle-v0", "sb3_gcslnf/FourRoom-v0"
LIDAR, PUSHER = "sb3_gcslnf/LidarNav-v0", "sb3_gcslnf/Pusher-v0"
CAR, CAR_FOUR_ROOM = "sb3_gcslnf/CarPointMass-v0", "sb3_gcslnf/CarFourRoom-v0"
FETCH = ("sb3_gcslnf/FetchReach-v0", "sb3_gcslnf/FetchPush-v0")
CORE = (POINT_MASS, OBSTACLE, FOUR_ROOM, LIDAR, PUSHER, CAR, CAR_FOUR_ROOM)
HALVES = [(0.0, 0.0, 100.0, 200.0), (100.0, 0.0, 200.0, 200.0)]  # together they cover the whole LiDAR map

pytestmark = pytest.mark.filterwarnings("ignore:.*initialised with render_mode:UserWarning")  # gymnasium's own notice


def make(env_id: str, **kwargs) -> gym.Env:
    """``gym.make(env_id, **kwargs)``; the bare env from the entry point where ``render_mode`` is not a string, which
    ``gym.make`` itself cannot read."""
    if env_id in FETCH:
        pytest.importorskip("gymnasium_robotics")
    if isinstance(kwargs.get("render_mode", ""), str):
        return gym.make(env_id, **kwargs)
    return load_env_creator(ENVIRONMENTS[env_id].entry_point)(**kwargs)


def refused(env_id: str, value, name: str, **others) -> tuple:
    """An attack: ``env_id`` built with ``name=value`` (and ``others``) must refuse ``name`` and ``value``."""
    return env_id, {name: value, **others}, name, value


def attacks() -> list[tuple]:
    cases = [refused(env_id, value, "reward_type") for env_id in ENVIRONMENTS for value in ("sprase", None, 1)]
    cases += [refused(env_id, value, "render_mode") for env_id in ENVIRONMENTS for value in ("bogus", 3)]
    cases += [
        refused(env_id, value, "distance_threshold") for env_id in CORE + FETCH for value in (0.0, -0.05, NAN, INF, "0.05")
    ]
    for env_id in (POINT_MASS, OBSTACLE, FOUR_ROOM, PUSHER):
        cases += [refused(env_id, value, "step_size") for value in (0.0, -0.05, NAN, INF, "0.05", True)]
        cases += [refused(env_id, value, "noise_std") for value in (-0.01, NAN, INF, "0")]
    for env_id in (POINT_MASS, OBSTACLE, PUSHER, CAR):
        cases += [refused(env_id, value, "bound") for value in (0.0, -1.0, NAN, INF, 1e39, None)]
    cases += [refused(OBSTACLE, value, "obstacle_radius") for value in (5.0, NAN, -0.1, 1.0, INF, "0.4", None)]
    cases += [
        refused(OBSTACLE, value, "obstacle_center")
        for value in ((5.0, 0.0), (NAN, 0.0), (0.0, 0.0, 0.0), "ab", (1.0, 0.0), None, [[0.0, 0.0]], (True, 0.0))
    ]
    cases.append(refused(OBSTACLE, 0.4, "obstacle_radius", obstacle_center=(0.7, 0.0)))  # the disc would meet x = 1
    for env_id in (FOUR_ROOM, CAR_FOUR_ROOM):
        cases += [refused(env_id, value, "layout") for value in (None, 3, "default")]
        cases.append(refused(env_id, 1.0, "bound"))  # the layout sets it
    cases += [refused(LIDAR, value, "map_size") for value in (0, -200.0, NAN, INF, "200")]
    cases += [
        refused(LIDAR, value, "obstacles")
        for value in (
            [(0.0, 0.0, 200.0, 200.0)],
            HALVES,
            [(10.0, 10.0, 5.0, 20.0)],
            [(0.0, 0.0, 300.0, 10.0)],
            "abc",
            [(1.0, 2.0, 3.0)],
            [(0.0, 0.0, NAN, 1.0)],
            [[1.0, 2.0], [3.0, 4.0]],
        )
    ]
    cases.append(refused(LIDAR, "center", "start", obstacles=[(90.0, 90.0, 110.0, 110.0)]))  # the centre is blocked
    cases += [refused(LIDAR, value, "n_beams") for value in (0, -1, 2.5, True, "64")]
    cases += [refused(LIDAR, value, "move_step") for value in (0.0, -10.0, 200.0, NAN)]
    cases += [refused(LIDAR, value, "length_scale") for value in (0, -1.0, NAN, INF, 1e-40)]
    cases += [refused(LIDAR, value, "max_range") for value in (0.0, -1.0, INF, NAN)]
    cases += [refused(LIDAR, value, "position_unit") for value in (0.0, -1.0, NAN)]
    cases += [refused(LIDAR, "corner", "start"), refused(LIDAR, "half", "goal_heading")]
    cases += [refused(PUSHER, value, "puck_size") for value in (-0.1, 0.0, 1.0, NAN, INF)]
    cases += [refused(PUSHER, value, "ee_size") for value in (-0.01, 0.8, NAN)]  # 0.8: no room beside the 0.2 puck
    cases += [refused(PUSHER, "corner", "puck_region"), refused(PUSHER, "inside", "goal_region")]
    for env_id in (CAR, CAR_FOUR_ROOM):
        cases += [refused(env_id, value, "dt") for value in (0.0, -0.1, NAN, INF, 1e300)]  # 1e300: max_accel * dt overflows
        cases += [refused(env_id, value, "max_accel") for value in (0.0, -1.0, NAN)]
        cases += [refused(env_id, value, "max_speed") for value in (0.0, INF, 1e39)]
        cases.append(refused(env_id, "abs", "brake"))
    for env_id in FETCH:
        cases += [refused(env_id, "inverse_l2", "reward_type"), refused(env_id, "depth_array", "render_mode")]
        cases += [refused(env_id, 0, "width"), refused(env_id, 2.5, "height"), refused(env_id, 3, "default_camera_config")]
    return cases


ATTACKS = attacks()


def attack_id(case: tuple) -> str:
    env_id, kwargs, *_ = case
    return f"{ENVIRONMENTS[env_id].name}-" + ",".join(f"{key}={value!r}" for key, value in kwargs.items())


@pytest.mark.timeout(10)
@pytest.mark.parametrize("env_id, kwargs, name, value", ATTACKS, ids=[attack_id(case) for case in ATTACKS])
def test_a_meaningless_argument_is_refused_when_the_env_is_built_naming_it(env_id, kwargs, name, value):
    with pytest.raises(ValueError) as error:
        make(env_id, **kwargs)
    message = str(error.value)
    assert message.startswith(f"{name} must be ") and message.endswith(f", got {value!r}"), message


def test_the_messages_give_the_allowed_range_or_choices():
    expected = {
        (OBSTACLE, "obstacle_radius", 5.0): "obstacle_radius must be a finite number in [0, 1) so that free space remains",
        (LIDAR, "map_size", 0): "map_size must be positive and finite",
        (LIDAR, "length_scale", 0): "length_scale must be positive and finite",
        (PUSHER, "puck_size", -0.1): "puck_size must be a finite number in (0, 1) so that the puck fits on the map",
        (CAR, "dt", 0.0): "dt must be positive and finite",
        (POINT_MASS, "render_mode", "bogus"): "render_mode must be one of 'human', 'rgb_array', None",
        (POINT_MASS, "reward_type", "sprase"): "reward_type must be one of 'sparse', 'l2', 'inverse_l2'",
        (FETCH[0], "reward_type", "sprase"): "reward_type must be one of 'sparse', 'dense', 'l2'",
    }
    for (env_id, name, value), start in expected.items():
        if env_id in FETCH and importlib.util.find_spec("gymnasium_robotics") is None:
            continue  # the robotics extra is missing
        with pytest.raises(ValueError) as error:
            make(env_id, **{name: value})
        assert str(error.value) == f"{start}, got {value!r}"


@pytest.mark.parametrize(
    "kwargs",
    [
        {"door_width": 0.0},
        {"door_width": 1.3},
        {"door_width": 0.5, "door_center": 0.2},
        {"door_width": NAN},
        {"door_center": 0.0},
        {"door_center": 1.2},
        {"door_center": NAN},
        {"bound": 0.0},
        {"bound": INF},
        {"wall_width": -0.01},
        {"wall_width": NAN},
    ],
)
def test_a_four_room_layout_without_doorways_on_its_walls_is_refused(kwargs):
    name = "door_width" if "door_width" in kwargs else next(iter(kwargs))
    with pytest.raises(ValueError, match=rf"^{name} must be .*, got {kwargs[name]!r}$"):
        FourRoomLayout(**kwargs)


@pytest.mark.timeout(10)
def test_a_lidar_map_with_a_sliver_of_free_space_gives_up_sampling_naming_the_arguments():
    sliver = [(0.0, 0.0, 100.0, 200.0), (100.001, 0.0, 200.0, 200.0)]  # free: 0.2 of 40000 square units
    env = gym.make(LIDAR, obstacles=sliver, start="uniform")
    with pytest.raises(ValueError, match=rf"no free pose .* {SAMPLING_TRIES} uniform draws: .*map_size=200.0, obstacles="):
        env.reset(seed=0)


@pytest.mark.timeout(10)
def test_a_pusher_whose_puck_leaves_the_end_effector_almost_no_room_gives_up_sampling_naming_the_arguments():
    env = gym.make(PUSHER, puck_size=0.9999998, ee_size=1e-7)  # valid sizes, but start states are all but impossible
    with pytest.raises(ValueError, match=r"no state of PusherEnv .*bound=0.5, puck_size=0.9999998, ee_size=1e-07 leave"):
        env.reset(seed=0)


class Walled(PointMassEnv):
    """A point mass whose map has no free position at all."""

    def is_free(self, position: np.ndarray) -> bool:
        return False


@pytest.mark.timeout(10)
def test_a_point_mass_without_free_positions_gives_up_sampling_naming_the_arguments():
    with pytest.raises(ValueError, match=r"no free position of Walled .*the arguments bound=1.0 leave"):
        Walled().reset(seed=0)


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        (OBSTACLE, {"obstacle_radius": 0.0}),
        (OBSTACLE, {"obstacle_radius": 0.69, "obstacle_center": (0.3, -0.3)}),
        (POINT_MASS, {"noise_std": 0.0, "bound": 1}),
        (PUSHER, {"ee_size": 0.0, "puck_size": 0.999}),
        (LIDAR, {"obstacles": (), "max_range": None, "position_unit": None}),
        (LIDAR, {"obstacles": (30, 30, 70, 60)}),
        (LIDAR, {"obstacles": [(0.0, 0.0, 100.0, 200.0)], "start": "uniform"}),
        (FOUR_ROOM, {"layout": FourRoomLayout(door_center=0.2, door_width=0.4)}),
        (CAR, {"max_speed": 1}),
    ],
)
def test_edge_values_that_make_sense_are_accepted(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    observation, _ = env.reset(seed=0)
    assert env.observation_space.contains(observation)


def real(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats in [low, high]; no subnormals (MuJoCo, once loaded for Fetch, flushes them to zero)."""
    return st.floats(low, high, allow_subnormal=False)


def layouts(draw) -> FourRoomLayout:
    bound = draw(real(0.3, 5.0))
    door_center = bound * draw(real(0.1, 0.9))
    return FourRoomLayout(bound, door_center, 2 * min(door_center, bound - door_center) * draw(real(0.05, 1.0)))


@st.composite
def valid_arguments(draw, env_id: str) -> dict:
    """A few valid keyword sets of ``env_id``, away from the edges of free space."""
    if env_id in FETCH:
        return {"reward_type": draw(st.sampled_from(["sparse", "dense", "l2"]))}
    kwargs = {
        "reward_type": draw(st.sampled_from(["sparse", "l2", "inverse_l2"])),
        "distance_threshold": draw(real(1e-3, 2)),
    }
    if env_id in (CAR, CAR_FOUR_ROOM):
        kwargs.update(
            dt=draw(real(1e-3, 0.5)),
            max_accel=draw(real(0.1, 10)),
            max_speed=draw(real(0.1, 10)),
            brake=draw(st.sampled_from(["reverse", "stop"])),
        )
        kwargs.update({"layout": layouts(draw)} if env_id == CAR_FOUR_ROOM else {"bound": draw(real(0.2, 5))})
    elif env_id == LIDAR:
        side = draw(real(20.0, 500.0))
        corners = draw(st.lists(st.tuples(real(0.0, 0.8), real(0.0, 0.8), real(0.0, 0.2), real(0.0, 0.2)), max_size=4))
        obstacles = [(x * side, y * side, (x + w) * side, (y + h) * side) for x, y, w, h in corners]
        centre_free = all(not (x0 <= side / 2 <= x1 and y0 <= side / 2 <= y1) for x0, y0, x1, y1 in obstacles)
        kwargs.update(
            map_size=side,
            obstacles=obstacles,
            n_beams=draw(st.integers(1, 64)),
            move_step=side * draw(real(0.01, 0.3)),
            length_scale=draw(real(0.5, 500.0)),
            start=draw(st.sampled_from(["uniform", "center"])) if centre_free else "uniform",
            goal_heading=draw(st.sampled_from(["quarter", "uniform"])),
            max_range=draw(st.none() | real(1.0, 1000.0)),
            position_unit=draw(st.none() | real(1.0, 500.0)),
        )
    elif env_id == PUSHER:
        bound = draw(real(0.2, 3.0))
        puck_size = bound * draw(real(0.05, 0.9))
        kwargs.update(
            bound=bound,
            puck_size=puck_size,
            ee_size=(2 * bound - puck_size) * draw(real(0.0, 0.5)),
            step_size=bound * draw(real(0.005, 0.2)),
            noise_std=draw(real(0.0, 0.05)),
            puck_region=draw(st.sampled_from(["inside", "map"])),
            goal_region=draw(st.sampled_from(["map", None])),
        )
    else:  # the point-mass family
        kwargs.update(step_size=draw(real(1e-3, 0.5)), noise_std=draw(real(0.0, 0.1)))
        if env_id == FOUR_ROOM:
            kwargs["layout"] = layouts(draw)
        else:
            kwargs["bound"] = bound = draw(real(0.2, 10.0))
        if env_id == OBSTACLE:
            center = (bound * draw(real(-0.8, 0.8)), bound * draw(real(-0.8, 0.8)))
            kwargs.update(obstacle_center=center, obstacle_radius=(bound - max(map(abs, center))) * draw(real(0.0, 0.99)))
    return kwargs


def assert_finite_and_inside(env: gym.Env, observation: dict) -> None:
    for key, value in observation.items():
        assert np.all(np.isfinite(value)), (key, value)
    assert env.observation_space.contains(observation), observation


@pytest.mark.timeout(120)
@pytest.mark.parametrize("env_id", list(ENVIRONMENTS))
@settings(max_examples=4, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_valid_random_arguments_give_finite_observations_inside_the_space(env_id, data):
    env = make(env_id, **data.draw(valid_arguments(env_id), label="kwargs"))
    env.action_space.seed(0)
    observation, _ = env.reset(seed=data.draw(st.integers(0, 2**16), label="seed"))
    assert_finite_and_inside(env, observation)
    for _ in range(20):
        observation, reward, *_ = env.step(env.action_space.sample())
        assert_finite_and_inside(env, observation)
        assert np.isfinite(reward)
