"""The paper's environments, registered with Gymnasium under ``sb3_gcslnf/...``."""

from gymnasium.envs.registration import register, registry

from sb3_gcslnf.envs.car import CarPointMassEnv
from sb3_gcslnf.envs.car_four_room import CarFourRoomEnv
from sb3_gcslnf.envs.fetch import FetchDistanceInfo, make_fetch_push, make_fetch_reach
from sb3_gcslnf.envs.four_room import FourRoomEnv
from sb3_gcslnf.envs.four_room_layout import FourRoomLayout
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.lidar_nav import LidarNavEnv
from sb3_gcslnf.envs.point_mass import PointMassEnv
from sb3_gcslnf.envs.point_mass_obstacle import PointMassObstacleEnv
from sb3_gcslnf.envs.pusher import PusherEnv

# id -> (entry point, horizon T)
ENVIRONMENTS = {
    "sb3_gcslnf/PointMass-v0": ("sb3_gcslnf.envs.point_mass:PointMassEnv", 50),
    "sb3_gcslnf/PointMassObstacle-v0": ("sb3_gcslnf.envs.point_mass_obstacle:PointMassObstacleEnv", 70),
    "sb3_gcslnf/FourRoom-v0": ("sb3_gcslnf.envs.four_room:FourRoomEnv", 70),
    "sb3_gcslnf/LidarNav-v0": ("sb3_gcslnf.envs.lidar_nav:LidarNavEnv", 50),
    "sb3_gcslnf/Pusher-v0": ("sb3_gcslnf.envs.pusher:PusherEnv", 50),
    "sb3_gcslnf/CarPointMass-v0": ("sb3_gcslnf.envs.car:CarPointMassEnv", 50),
    "sb3_gcslnf/CarFourRoom-v0": ("sb3_gcslnf.envs.car_four_room:CarFourRoomEnv", 100),
    # Need the `robotics` extra (gymnasium-robotics, mujoco < 3.12).
    "sb3_gcslnf/FetchReach-v0": ("sb3_gcslnf.envs.fetch:make_fetch_reach", 50),
    "sb3_gcslnf/FetchPush-v0": ("sb3_gcslnf.envs.fetch:make_fetch_push", 50),
}

# The envs that need nothing beyond the core dependencies.
CORE_ENVIRONMENTS = tuple(env_id for env_id in ENVIRONMENTS if "Fetch" not in env_id)


def register_envs() -> None:
    """Register every environment once; importing ``sb3_gcslnf`` calls this."""
    for env_id, (entry_point, horizon) in ENVIRONMENTS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, max_episode_steps=horizon)


__all__ = [
    "CORE_ENVIRONMENTS",
    "ENVIRONMENTS",
    "CarFourRoomEnv",
    "CarPointMassEnv",
    "FetchDistanceInfo",
    "FourRoomEnv",
    "FourRoomLayout",
    "GoalEnv",
    "LidarNavEnv",
    "PointMassEnv",
    "PointMassObstacleEnv",
    "PusherEnv",
    "make_fetch_push",
    "make_fetch_reach",
    "register_envs",
]
