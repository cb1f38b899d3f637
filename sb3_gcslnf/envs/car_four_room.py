"""Car-racing point mass in the four-room layout (paper section 5.4.2).

The dynamics of :class:`CarPointMassEnv` on ``[-1.2, 1.2]^2`` with the walls
of :class:`FourRoomLayout`: a step whose segment crosses a wall outside a
doorway is refused and the car stops (position kept, velocity 0). Horizon
T = 100 (paths between rooms bend through doorways, with braking).
"""

from __future__ import annotations

import numpy as np

from sb3_gcslnf.envs.canvas import Canvas
from sb3_gcslnf.envs.car import CarPointMassEnv
from sb3_gcslnf.envs.four_room_layout import FourRoomLayout


class CarFourRoomEnv(CarPointMassEnv):
    """:param layout: wall geometry; its ``bound`` is the map's half-width."""

    def __init__(self, layout: FourRoomLayout = FourRoomLayout(), **kwargs):
        super().__init__(bound=layout.bound, **kwargs)
        self.layout = layout

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        return self.layout.is_move_allowed(start, end)

    def draw_map(self, canvas: Canvas) -> None:
        self.layout.draw(canvas)
