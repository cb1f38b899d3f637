"""The readings of the under-specified envs that the calibration measures: row -> reading -> the env's keyword
arguments ("default": the env as registered). Each is a ``gym.make`` keyword set, run through
``RunSpec(env_overrides=...)``; the baseline columns choose between them (``reproduction/benchmarks/calibration.py``)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from gcslnf_reproduction.identity import NEUTRAL_SETTINGS

# LiDAR: what the agent meets (start, goal, sensor, map). The registered reading starts at the centre, draws goal
# headings in [0, 2 pi) and reports the position error in half-sides of the map (the unit under which the paper's
# columns that learned nothing sit at an agent's that never moves); the others spell the registration before the
# calibration (a uniform start, quarter goal headings)
LIDAR_FORMER: dict[str, Any] = {"start": "uniform", "goal_heading": "quarter", "position_unit": None}
LIDAR: dict[str, dict[str, Any]] = {
    "uniform_start_quarter_heading": dict(LIDAR_FORMER),
    "center_start": {**LIDAR_FORMER, "start": "center"},  # the paper names no start; a fixed one puts HER near its columns
    "uniform_heading": {**LIDAR_FORMER, "goal_heading": "uniform"},  # "(x, y, a) ... all uniformly sampled"
    "center_start_uniform_heading": {**LIDAR_FORMER, "start": "center", "goal_heading": "uniform"},
    "range50": {**LIDAR_FORMER, "max_range": 50.0},  # a sensor of limited range: scans see local structure only
    # fewer, larger obstacles (the paper's Figure 4 shows its map; its text gives no coordinates)
    "three_blocks": {
        **LIDAR_FORMER,
        "obstacles": ((40.0, 40.0, 90.0, 80.0), (120.0, 100.0, 170.0, 160.0), (30.0, 120.0, 70.0, 180.0)),
    },
}
# ... and each of them with the position error in units of the map's side (200) instead of half of it: the paper
# states no unit (the same runs, other numbers). Added after the first scores of the calibration were known; that of
# the central start with uniform goal headings was the registered reading until the default went back to half-sides
SIDE_UNIT = {"position_unit": 200.0}
# the pusher's puck goals where its starts are, as registered until the calibration chose goals over the whole map
GOALS_AS_STARTS: dict[str, Any] = {"goal_region": None}

READINGS: dict[str, dict[str, dict[str, Any]]] = {
    "lidar": {
        "default": {},
        **LIDAR,
        **{f"{name}_side_unit": {**kwargs, **SIDE_UNIT} for name, kwargs in LIDAR.items()},
        # the registered reading with the scan in map units, as the sensor measures it (the paper states no scaling;
        # ours divides by half the side), the success test on the same distance in map units
        "raw_scan": {"length_scale": 1.0, "distance_threshold": 100.0},
        # perception or control: the true pose (x, y, heading) as observation and goals, the scan left out; success
        # within about one move of the goal pose
        "pose": {"observation": "pose", "distance_threshold": 0.1},
    },
    "pusher": {
        # starts of a whole puck, goals over the observation's range (goal_region="map", the registered reading,
        # chosen by the calibration): the no-move level 0.47 is the paper's non-learning columns' (HER DQN 0.463,
        # HER A2C 0.458, CGCRL 0.465)
        "default": {},
        # the others keep the goals where the starts are (goal_region=None, the registration before the calibration)
        "goal_inside": GOALS_AS_STARTS,
        "puck_map": {**GOALS_AS_STARTS, "puck_region": "map"},  # "initial states and goals are uniformly selected
        # from the state space"
        "ee_body": {**GOALS_AS_STARTS, "ee_size": 0.05},  # an end effector with a body of one step
        "puck_map_ee_body": {**GOALS_AS_STARTS, "puck_region": "map", "ee_size": 0.05},
        "step0025": {**GOALS_AS_STARTS, "step_size": 0.025},  # point mass's step scaled to a map half its side
    },
    "car_four_room": {  # the paper's "gas usage and braking force"
        "default": {},  # brake="reverse": the brake pedal pushes towards -x / -y
        "brake_stop": {"brake": "stop"},  # the brake slows the car towards rest
    },
}

# env keyword arguments that change only the unit in which ``info`` reports a metric (keyword -> that metric): a
# reading that differs from another only by them has the runs of the one at their former default (the value of
# ``identity.NEUTRAL_SETTINGS``, at which the runs were made), their figures rescaled
REPORTING_ONLY = {"position_unit": "position_distance"}
# ... and that former default of each: a run that does not name its unit reported in it
FORMER_UNITS = {key: NEUTRAL_SETTINGS["*"][f"env.{key}"] for key in REPORTING_ONLY}


def reporting_factors(env_id: str, kwargs: dict[str, Any], source: dict[str, Any]) -> dict[str, float]:
    """Metric -> the factor from the figures of a run of ``env_id`` made with the keywords ``source`` to those of
    the same run made with ``kwargs``, for each ``REPORTING_ONLY`` keyword whose resolved value differs."""
    if not set(REPORTING_ONLY) & {*source, *kwargs}:
        return {}
    units = []
    for arguments in (source, kwargs):
        env = gym.make(env_id, **arguments)
        units.append({key: getattr(env.unwrapped, key) for key in REPORTING_ONLY if hasattr(env.unwrapped, key)})
        env.close()
    return {metric: units[0][key] / units[1][key] for key, metric in REPORTING_ONLY.items()
            if key in units[1] and units[0][key] != units[1][key]}  # fmt: skip
