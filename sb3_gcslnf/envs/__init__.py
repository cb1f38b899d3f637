"""The paper's environments, registered with Gymnasium under ``sb3_gcslnf/...``.

Each env module declares its :class:`EnvEntry`; ``ENVIRONMENTS`` collects them (id -> entry).
"""

from sb3_gcslnf.envs.car import CAR_POINT_MASS_ENTRY, CarPointMassEnv
from sb3_gcslnf.envs.car_four_room import CAR_FOUR_ROOM_ENTRY, CarFourRoomEnv
from sb3_gcslnf.envs.fetch import FETCH_PUSH_ENTRY, FETCH_REACH_ENTRY, FetchDistanceInfo, make_fetch_push, make_fetch_reach
from sb3_gcslnf.envs.four_room import FOUR_ROOM_ENTRY, FourRoomEnv
from sb3_gcslnf.envs.four_room_layout import FourRoomLayout
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.lidar_nav import LIDAR_NAV_ENTRY, LidarNavEnv
from sb3_gcslnf.envs.point_mass import POINT_MASS_ENTRY, PointMassEnv
from sb3_gcslnf.envs.point_mass_obstacle import POINT_MASS_OBSTACLE_ENTRY, PointMassObstacleEnv
from sb3_gcslnf.envs.pusher import PUSHER_ENTRY, PusherEnv
from sb3_gcslnf.envs.registry import EnvEntry

#: Gymnasium id -> what the package knows about the env (horizon, table metrics, scripted policy, ...)
ENVIRONMENTS: dict[str, EnvEntry] = {
    entry.id: entry
    for entry in (
        POINT_MASS_ENTRY,
        POINT_MASS_OBSTACLE_ENTRY,
        FOUR_ROOM_ENTRY,
        LIDAR_NAV_ENTRY,
        PUSHER_ENTRY,
        CAR_POINT_MASS_ENTRY,
        CAR_FOUR_ROOM_ENTRY,
        FETCH_REACH_ENTRY,  # Fetch needs the `robotics` extra (gymnasium-robotics, mujoco < 3.12).
        FETCH_PUSH_ENTRY,
    )
}

# The envs that need nothing beyond the core dependencies.
CORE_ENVIRONMENTS = tuple(env_id for env_id, entry in ENVIRONMENTS.items() if entry.extra is None)


def register_envs() -> None:
    """Register every environment once; importing ``sb3_gcslnf`` calls this."""
    for entry in ENVIRONMENTS.values():
        entry.register()


__all__ = [
    "CORE_ENVIRONMENTS",
    "ENVIRONMENTS",
    "CarFourRoomEnv",
    "CarPointMassEnv",
    "EnvEntry",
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
