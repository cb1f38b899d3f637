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

from sb3_gcslnf.envs.arguments import instance, non_negative, number, observation_bound, refuse
from sb3_gcslnf.envs.canvas import GREY, Canvas


@dataclass(frozen=True)
class FourRoomLayout:
    """The map ``[-bound, bound]^2``; each doorway centred at ``door_center`` from the centre on its half-wall,
    ``door_width`` wide and wholly on that half-wall, so that every room opens into its two neighbours."""

    bound: float = 1.2
    door_center: float = 0.6
    door_width: float = 0.4
    wall_width: float = 0.03  # drawing only; the walls have no thickness in the dynamics

    def __post_init__(self):
        observation_bound("bound", self.bound)
        on_its_wall = "so that each doorway lies on its half-wall"
        number("door_center", self.door_center, 0.0, self.bound, low_open=True, high_open=True, reason=on_its_wall)
        widest = 2 * min(self.door_center, self.bound - self.door_center)
        number("door_width", self.door_width, 0.0, widest, low_open=True, reason=on_its_wall)
        non_negative("wall_width", self.wall_width)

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

    def doors(self, points: int = 9) -> dict[tuple[int, int], np.ndarray]:
        """(room, room) -> ``points`` points across the doorway between them, rooms numbered as ``room_of``."""
        across = np.linspace(-self.door_width / 2, self.door_width / 2, points)
        c, zero = self.door_center, np.zeros(points)
        return {
            (0, 1): np.stack([zero, -c + across], 1),  # the lower half of the wall x = 0
            (2, 3): np.stack([zero, c + across], 1),  # its upper half
            (0, 2): np.stack([-c + across, zero], 1),  # the left half of the wall y = 0
            (1, 3): np.stack([c + across, zero], 1),  # its right half
        }

    def shortest_path_lengths(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Length of the shortest path between each pair of positions (N, 2) through the doorways, each door
        crossed at the best of 9 points across it: the straight line within a room, one door to a neighbouring
        room, the better of the two two-door routes to the opposite room."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        rooms_a, rooms_b = ((x[:, 0] >= 0).astype(int) + 2 * (x[:, 1] >= 0) for x in (a, b))
        doors = {**self.doors(), **{(j, i): door for (i, j), door in self.doors().items()}}
        lengths = np.linalg.norm(a - b, axis=1)
        for index in np.flatnonzero(rooms_a != rooms_b):
            lengths[index] = self._through_doors(a[index], b[index], int(rooms_a[index]), int(rooms_b[index]), doors)
        return lengths

    @staticmethod
    def _through_doors(a: np.ndarray, b: np.ndarray, start: int, end: int, doors: dict) -> float:
        if (start, end) in doors:  # neighbouring rooms
            door = doors[start, end]
            return float(np.min(np.linalg.norm(door - a, axis=1) + np.linalg.norm(door - b, axis=1)))
        best = np.inf
        for middle in {0, 1, 2, 3} - {start, end}:  # the two rooms beside both
            first, second = doors[start, middle], doors[middle, end]
            hops = np.linalg.norm(first[:, None] - second[None], axis=2)
            total = np.linalg.norm(first - a, axis=1)[:, None] + hops + np.linalg.norm(second - b, axis=1)[None]
            best = min(best, float(total.min()))
        return best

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
        instance("layout", layout, FourRoomLayout)
        if "bound" in kwargs:
            raise refuse("bound", "left out: the layout's bound sets the map (FourRoomLayout(bound=...))", kwargs["bound"])
        super().__init__(bound=layout.bound, **kwargs)  # type: ignore[call-arg]  # the env class after the mixin takes it
        self.layout = layout

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        """A move is refused when it crosses a wall outside a doorway."""
        return self.layout.is_move_allowed(start, end)

    def shortest_path_lengths(self, goals: np.ndarray, other_goals: np.ndarray) -> np.ndarray:
        """Shortest paths through the doorways between the positions (the first two coordinates) of goals."""
        return self.layout.shortest_path_lengths(np.asarray(goals)[:, :2], np.asarray(other_goals)[:, :2])

    def draw_map(self, canvas: Canvas) -> None:
        self.layout.draw(canvas)
