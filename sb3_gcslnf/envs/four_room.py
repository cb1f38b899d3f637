"""2D four-room navigation (paper section 5.1.4).

The point-mass dynamics (five moves, step 0.05 plus N(0, 0.01^2) noise) on
``[-1.2, 1.2]^2`` with the walls of :class:`FourRoomLayout`; a move crossing a
wall outside a doorway is refused (the agent stays). Start and goal are
uniform over the map. Horizon T = 70; the scripted policy :func:`through_the_doors`
walks the shortest route of rooms.
"""

from __future__ import annotations

import numpy as np

from sb3_gcslnf.envs.four_room_layout import FourRoomWalls
from sb3_gcslnf.envs.point_mass import PointMassEnv, move_towards
from sb3_gcslnf.envs.registry import EnvEntry


class FourRoomEnv(FourRoomWalls, PointMassEnv):
    """The point mass in the four rooms; ``layout`` (a :class:`FourRoomLayout`) sets the walls and the map's half-width."""


def through_the_doors(env: FourRoomEnv, obs: dict[str, np.ndarray]) -> int:
    """Scripted near-optimal policy: straight to the goal within its room; otherwise to just past the doorway
    that begins the shorter route of rooms (through the door centres), one axis move at a time."""
    position, goal = obs["achieved_goal"], obs["desired_goal"]
    layout = env.layout
    here, there = layout.room_of(position), layout.room_of(goal)
    if here == there:
        return move_towards(goal - position, env.step_size / 2)
    centres = {rooms: door.mean(axis=0) for rooms, door in layout.doors(points=3).items()}
    centres.update({(j, i): centre for (i, j), centre in list(centres.items())})
    if (here, there) in centres:
        next_room = there
    else:  # the opposite room: through the neighbour with the shorter route

        def route(middle: int) -> float:
            first, second = centres[here, middle], centres[middle, there]
            return float(np.linalg.norm(first - position) + np.linalg.norm(second - first) + np.linalg.norm(goal - second))

        next_room = min(({0, 1, 2, 3} - {here, there}), key=route)
    door = centres[here, next_room]
    beyond = np.zeros(2)
    axis = 0 if door[0] == 0 else 1  # the wall's line: x = 0 or y = 0
    beyond[axis] = 0.1 * (1 if layout.room_of(door + np.eye(2)[axis] * 1e-3) == next_room else -1)
    return move_towards(door + beyond - position, env.step_size / 2)


FOUR_ROOM_ENTRY = EnvEntry(
    id="sb3_gcslnf/FourRoom-v0",
    entry_point="sb3_gcslnf.envs.four_room:FourRoomEnv",
    max_episode_steps=70,
    table_metrics=("distance",),
    scripted_policy=through_the_doors,
    scripted_policy_name="through the doors",
)
