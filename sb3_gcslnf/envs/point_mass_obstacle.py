"""Point-mass navigation with a disc obstacle (paper section 5.1.3).

The point-mass env of section 5.1.1 plus a disc of radius 0.4 at the origin.
A move whose end point lies in the disc, or whose segment crosses it, is
refused: the agent stays where it was. Start and goal are sampled uniformly
outside the disc. Horizon T = 70; the scripted policy is the point mass's
straight line (it stalls at the disc).
"""

from __future__ import annotations

import numpy as np

from sb3_gcslnf.envs.canvas import GREY, Canvas
from sb3_gcslnf.envs.point_mass import PointMassEnv, straight_line
from sb3_gcslnf.envs.registry import EnvEntry


def segment_distance_to_point(start: np.ndarray, end: np.ndarray, point: np.ndarray) -> float:
    """Shortest Euclidean distance between the segment ``start -> end`` and ``point``."""
    direction = end - start
    length_sq = float(direction @ direction)
    along = 0.0 if length_sq == 0.0 else float(np.clip((point - start) @ direction / length_sq, 0.0, 1.0))
    return float(np.linalg.norm(start + along * direction - point))


class PointMassObstacleEnv(PointMassEnv):
    """:param obstacle_radius: radius of the disc obstacle centred at ``obstacle_center``."""

    def __init__(self, obstacle_radius: float = 0.4, obstacle_center=(0.0, 0.0), **kwargs):
        super().__init__(**kwargs)
        self.obstacle_radius = obstacle_radius
        self.obstacle_center = np.asarray(obstacle_center, dtype=float)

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
)
