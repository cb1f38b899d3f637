"""The four-room wall geometry and the walls mixin shared by the discrete and the car 4-room envs.

GCSL's four-room layout scaled by 2: the map is ``[-1.2, 1.2]^2``; two walls
of zero thickness lie on the lines x = 0 and y = 0 and cut the map into four
rooms. Each of the four wall half-segments (x = 0 above and below the centre,
y = 0 left and right of it) has one doorway of width 0.4 centred at distance
0.6 from the centre, i.e. at (0, +-0.6) and (+-0.6, 0). A move is blocked when
its segment crosses a wall line outside a doorway.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sb3_gcslnf.envs.canvas import GREY, Canvas


@dataclass(frozen=True)
class FourRoomLayout:
    bound: float = 1.2
    door_center: float = 0.6
    door_width: float = 0.4
    wall_width: float = 0.03  # drawing only; the walls have no thickness in the dynamics

    def in_doorway(self, offset_along_wall: float) -> bool:
        """Whether a point of a wall line, at signed ``offset_along_wall`` from the centre, is open."""
        return abs(abs(offset_along_wall) - self.door_center) <= self.door_width / 2

    def _crossing_open(self, start: np.ndarray, end: np.ndarray, axis: int) -> bool:
        """True unless the move crosses the wall line ``coordinate[axis] = 0`` outside a doorway."""
        if (start[axis] < 0) == (end[axis] < 0):
            return True
        fraction = start[axis] / (start[axis] - end[axis])
        other = 1 - axis
        return self.in_doorway(start[other] + fraction * (end[other] - start[other]))

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        return self._crossing_open(start, end, axis=0) and self._crossing_open(start, end, axis=1)

    def room_of(self, position: np.ndarray) -> int:
        """Room index 0..3: bit 0 set right of x = 0, bit 1 set above y = 0."""
        return int(position[0] >= 0) + 2 * int(position[1] >= 0)

    def draw(self, canvas: Canvas) -> None:
        half_door = self.door_width / 2
        closed_stretches = [
            (-self.bound, -self.door_center - half_door),
            (-self.door_center + half_door, self.door_center - half_door),
            (self.door_center + half_door, self.bound),
        ]
        for low, high in closed_stretches:
            canvas.segment((0.0, low), (0.0, high), self.wall_width, GREY)
            canvas.segment((low, 0.0), (high, 0.0), self.wall_width, GREY)


DEFAULT_LAYOUT = FourRoomLayout()


class FourRoomWalls:
    """Mixin that puts a 2-D env (with ``bound``, ``is_move_allowed`` and ``draw_map``) in a four-room layout;
    list it before the env class.

    :param layout: wall geometry; its ``bound`` is the map's half-width.
    """

    def __init__(self, layout: FourRoomLayout = DEFAULT_LAYOUT, **kwargs):
        super().__init__(bound=layout.bound, **kwargs)  # type: ignore[call-arg]  # the env class after the mixin takes it
        self.layout = layout

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        """A move is refused when it crosses a wall outside a doorway."""
        return self.layout.is_move_allowed(start, end)

    def draw_map(self, canvas: Canvas) -> None:
        self.layout.draw(canvas)
