"""Point-mass navigation with a disc obstacle (paper section 5.1.3).

The point-mass env of section 5.1.1 plus a disc of radius 0.4 at the origin.
A move whose end point lies in the disc, or whose segment crosses it, is
refused: the agent stays where it was. Start and goal are sampled uniformly
outside the disc. Horizon T = 70; the scripted policy is the point mass's
straight line (it stalls at the disc).

Each step's ``info["route"]`` says how the disc bears on the episode (its start and goal), so that evaluations
can report the kinds of episode apart: ``"free"`` (the straight segment misses the disc), ``"axis"`` (the disc
blocks the segment, but a path of the four moves that never steps away from the goal misses it: one of the two
axis-first paths, all of x then all of y or y then x) or ``"detour"`` (both axis-first paths cross the disc,
so the shortest path of the four moves is longer than the L1 distance).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sb3_gcslnf.envs.arguments import number, point_inside
from sb3_gcslnf.envs.canvas import GREY, Canvas
from sb3_gcslnf.envs.point_mass import PointMassEnv, straight_line
from sb3_gcslnf.envs.registry import EnvEntry


def segment_distance_to_point(start: np.ndarray, end: np.ndarray, point: np.ndarray) -> float:
    """Shortest Euclidean distance between the segment ``start -> end`` and ``point``."""
    direction = end - start
    length_sq = float(direction @ direction)
    along = 0.0 if length_sq == 0.0 else float(np.clip((point - start) @ direction / length_sq, 0.0, 1.0))
    return float(np.linalg.norm(start + along * direction - point))


ROUTES = ("free", "axis", "detour")  # the values of ``info["route"]``, from the easiest kind of episode


class PointMassObstacleEnv(PointMassEnv):
    """:param obstacle_radius: radius of the disc obstacle centred at ``obstacle_center``; the disc must keep clear
        of the map's border (radius in ``[0, bound - max |centre coordinate|)``), so that the free space around it
        is one connected ring.
    :param obstacle_center: the disc's centre, two numbers in ``(-bound, bound)``.
    """

    def __init__(self, obstacle_radius: float = 0.4, obstacle_center=(0.0, 0.0), **kwargs):
        super().__init__(**kwargs)
        center = point_inside(
            "obstacle_center", obstacle_center, self.bound, reason="so that the disc's centre lies on the map"
        )
        room = self.bound - float(np.max(np.abs(center)))
        number("obstacle_radius", obstacle_radius, 0.0, room, high_open=True, reason="so that free space remains")
        self.obstacle_radius = obstacle_radius
        self.obstacle_center = np.asarray(obstacle_center, dtype=float)
        self.route = "free"

    def crosses_disc(self, start: np.ndarray, end: np.ndarray) -> bool:
        """Whether the straight segment from ``start`` to ``end`` passes through the disc (a move along it is refused)."""
        return not self.is_move_allowed(start, end)

    def route_of(self, start: np.ndarray, goal: np.ndarray) -> str:
        """The kind of episode from ``start`` to ``goal``, one of ``ROUTES`` (see the module's docstring)."""
        if not self.crosses_disc(start, goal):
            return "free"
        corners = (np.array([goal[0], start[1]]), np.array([start[0], goal[1]]))
        if all(self.crosses_disc(start, corner) or self.crosses_disc(corner, goal) for corner in corners):
            return "detour"
        return "axis"

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        observation, info = super().reset(seed=seed, options=options)
        self.route = self.route_of(self.position, self.goal)
        return observation, {**info, "route": self.route}

    def _info(self) -> dict[str, Any]:
        return {**super()._info(), "route": self.route}

    def free_space_arguments(self) -> str:
        disc = f"obstacle_radius={self.obstacle_radius!r}, obstacle_center={self.obstacle_center.tolist()!r}"
        return f"{super().free_space_arguments()}, {disc}"

    def is_free(self, position: np.ndarray) -> bool:
        return float(np.linalg.norm(position - self.obstacle_center)) > self.obstacle_radius

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        return segment_distance_to_point(start, end, self.obstacle_center) > self.obstacle_radius

    def shortest_path_lengths(self, goals: np.ndarray, other_goals: np.ndarray) -> np.ndarray:
        """The straight line where it clears the disc, else the taut string around it: tangent, arc, tangent."""
        a, b = np.asarray(goals, float) - self.obstacle_center, np.asarray(other_goals, float) - self.obstacle_center
        r = self.obstacle_radius
        direction = b - a
        along = np.clip(np.sum(-a * direction, axis=-1) / np.maximum(np.sum(direction**2, axis=-1), 1e-12), 0.0, 1.0)
        clears = np.linalg.norm(a + along[..., None] * direction, axis=-1) >= r
        da, db = np.maximum(np.linalg.norm(a, axis=-1), r), np.maximum(np.linalg.norm(b, axis=-1), r)
        angle = np.arccos(np.clip(np.sum(a * b, axis=-1) / (da * db), -1.0, 1.0))
        arc = np.maximum(angle - np.arccos(r / da) - np.arccos(r / db), 0.0)
        around = np.sqrt(da**2 - r**2) + np.sqrt(db**2 - r**2) + r * arc
        return np.where(clears, np.linalg.norm(direction, axis=-1), around)

    def draw_map(self, canvas: Canvas) -> None:
        canvas.disc(self.obstacle_center, self.obstacle_radius, GREY)


POINT_MASS_OBSTACLE_ENTRY = EnvEntry(
    id="sb3_gcslnf/PointMassObstacle-v0",
    entry_point="sb3_gcslnf.envs.point_mass_obstacle:PointMassObstacleEnv",
    max_episode_steps=70,
    table_metrics=("distance",),
    scripted_policy=straight_line,
    scripted_policy_name="straight line",
    episode_kind_key="route",
    episode_kinds=ROUTES,
)
