"""2D four-room navigation (paper section 5.1.4).

The point-mass dynamics (five moves, step 0.05 plus N(0, 0.01^2) noise) on
``[-1.2, 1.2]^2`` with the walls of :class:`FourRoomLayout`; a move crossing a
wall outside a doorway is refused (the agent stays). Start and goal are
uniform over the map. Horizon T = 70.
"""

from __future__ import annotations

import numpy as np

from sb3_gcslnf.envs.canvas import Canvas
from sb3_gcslnf.envs.four_room_layout import FourRoomLayout
from sb3_gcslnf.envs.point_mass import PointMassEnv


class FourRoomEnv(PointMassEnv):
    """:param layout: wall geometry; its ``bound`` is the map's half-width."""

    def __init__(self, layout: FourRoomLayout = FourRoomLayout(), **kwargs):
        super().__init__(bound=layout.bound, **kwargs)
        self.layout = layout

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        return self.layout.is_move_allowed(start, end)

    def draw_map(self, canvas: Canvas) -> None:
        self.layout.draw(canvas)
