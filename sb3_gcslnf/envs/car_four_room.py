"""Car-racing point mass in the four-room layout (paper section 5.4.2).

The dynamics of :class:`CarPointMassEnv` on ``[-1.2, 1.2]^2`` with the walls
of :class:`FourRoomLayout`: a step whose segment crosses a wall outside a
doorway is refused and the car stops (position kept, velocity 0). Horizon
T = 100 (paths between rooms bend through doorways, with braking). The
scripted policy is the car's PD controller (it stalls at walls).
"""

from __future__ import annotations

from sb3_gcslnf.envs.car import CarPointMassEnv, car_pd
from sb3_gcslnf.envs.four_room_layout import FourRoomWalls
from sb3_gcslnf.envs.registry import EnvEntry


class CarFourRoomEnv(FourRoomWalls, CarPointMassEnv):
    """The car in the four rooms; ``layout`` (a :class:`FourRoomLayout`) sets the walls and the map's half-width."""


CAR_FOUR_ROOM_ENTRY = EnvEntry(
    id="sb3_gcslnf/CarFourRoom-v0",
    entry_point="sb3_gcslnf.envs.car_four_room:CarFourRoomEnv",
    max_episode_steps=100,
    table_metrics=("position_distance", "velocity_distance"),
    scripted_policy=car_pd,
    scripted_policy_name="PD controller",
)
