"""2D four-room navigation (paper section 5.1.4).

The point-mass dynamics (five moves, step 0.05 plus N(0, 0.01^2) noise) on
``[-1.2, 1.2]^2`` with the walls of :class:`FourRoomLayout`; a move crossing a
wall outside a doorway is refused (the agent stays). Start and goal are
uniform over the map. Horizon T = 70; the scripted policy is the point mass's
straight line (it stalls at walls).
"""

from __future__ import annotations

from sb3_gcslnf.envs.four_room_layout import FourRoomWalls
from sb3_gcslnf.envs.point_mass import PointMassEnv, straight_line
from sb3_gcslnf.envs.registry import EnvEntry


class FourRoomEnv(FourRoomWalls, PointMassEnv):
    """The point mass in the four rooms; ``layout`` (a :class:`FourRoomLayout`) sets the walls and the map's half-width."""


FOUR_ROOM_ENTRY = EnvEntry(
    id="sb3_gcslnf/FourRoom-v0",
    entry_point="sb3_gcslnf.envs.four_room:FourRoomEnv",
    max_episode_steps=70,
    table_metrics=("distance",),
    scripted_policy=straight_line,
    scripted_policy_name="straight line",
)
