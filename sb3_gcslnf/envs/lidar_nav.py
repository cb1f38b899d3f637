"""2D LiDAR navigation with obstacles (paper section 5.1.5).

Map ``[0, 200]^2`` with the rectangles of ``DEFAULT_OBSTACLES`` (an asymmetric layout of five blocks, one touching
the top border, so that no two poses see the same scan by symmetry). Pose (x, y, heading); the agent's heading is a
multiple of pi/2 and turns are +-pi/2. Each episode starts at the map's centre facing heading 0. Actions in the
paper's order: forward, backward (10 map units along the heading), turn right, turn left (pi/2), stay. A move that
would end in or pass through an obstacle, or leave the map, is refused (the pose is unchanged); the dynamics are
deterministic.

Observation and achieved goal: a 64-beam 360-degree range scan, beam k at angle heading + 2 pi k / 64, cast
analytically against the border and the obstacles and divided by ``length_scale`` = 100 (half the map side, so
the map reads as [0, 2]^2 like the point mass's [-1, 1]^2). Desired goal: the scan at a uniformly sampled free
pose, its heading uniform in [0, 2 pi). ``info`` adds the physical ``position_distance`` (Euclidean, in units of
half the map's side, ``position_unit`` = 100) and ``orientation_distance`` (absolute heading difference wrapped to
[0, pi], radians), the two numbers of the paper's table 3. The start, the goal heading and the unit are open in
the paper; the defaults are the reading under which its columns that learned nothing sit at an agent's that does
not move (the docs' calibration page).
``is_success`` thresholds the scan distance (default 1.0). Horizon T = 50. The scripted policy
:func:`lidar_straight_line` drives towards the goal using the true pose.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_gcslnf.envs.arguments import (
    FLOAT32_MAX,
    choice,
    integer,
    number,
    observation_bound,
    positive,
    rectangles,
    refuse,
    rejection_sample,
)
from sb3_gcslnf.envs.canvas import BLUE, GREEN, GREY, RED, Canvas
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.lidar_scan import DEFAULT_OBSTACLES, cast_rays, uncovered_area, wrapped_angle_difference
from sb3_gcslnf.envs.registry import EnvEntry

FORWARD, BACKWARD, TURN_RIGHT, TURN_LEFT, STAY = range(5)
QUARTER_TURN = np.pi / 2
# Exact unit vectors of the four headings 0, pi/2, pi, 3 pi/2 (no cos/sin round-off in the pose).
HEADING_VECTORS = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
# Quarter turns to the left still needed to face a heading -> the action that makes progress.
TURN_ACTIONS = {0: STAY, 1: TURN_LEFT, 2: TURN_LEFT, 3: TURN_RIGHT}


class LidarNavEnv(GoalEnv):
    """:param map_size: the map is ``[0, map_size]^2``; ``move_step`` (one move, map units) lies in ``(0, map_size)``.
    :param obstacles: rectangles ``(x_min, y_min, x_max, y_max)`` inside ``[0, map_size]^2`` that leave part of it
        free (and its centre, with ``start="center"``).
    :param length_scale: map units per unit of scan (and of ``position_distance`` where ``position_unit`` is None).
    :param distance_threshold: success threshold on the scan L2 distance (scaled units); 1.0 is
        about the median scan distance between two poses 5 map units apart (half a move).
    :param start: the readings of the start pose, which the paper does not state: ``"center"`` (the map's
        centre, heading 0) or ``"uniform"`` (a free pose and one of the four headings, uniformly).
    :param goal_heading: the goal's rotation angle a, "uniformly sampled" in the paper: ``"uniform"``
        (continuous in [0, 2 pi), which no pose of the agent matches exactly) or ``"quarter"`` (one of the four
        headings the agent can face).
    :param max_range: the sensor's range in map units (beams longer than it read it); None: unlimited.
    :param position_unit: map units per unit of the reported ``position_distance``, which the paper does not
        state: 100 (half the default map's side: the paper's HER columns, which learned nothing, then sit at the
        levels of an agent that stays or acts at random), 200 (the side) or None (``length_scale``). Only what
        ``info`` reports changes, never the scans.
    :param observation: ``"scan"`` (the paper's) or ``"pose"``: the true pose (x, y, cos, sin of the heading, the
        position divided by ``length_scale``) as observation and goals instead of the scan, to tell the mapping from
        scans apart from navigation.
    """

    STARTS = ("uniform", "center")
    GOAL_HEADINGS = ("quarter", "uniform")
    OBSERVATIONS = ("scan", "pose")

    def __init__(
        self,
        map_size: float = 200.0,
        obstacles=DEFAULT_OBSTACLES,
        n_beams: int = 64,
        move_step: float = 10.0,
        length_scale: float = 100.0,
        reward_type: str = "sparse",
        distance_threshold: float = 1.0,
        render_mode: str | None = None,
        start: str = "center",
        goal_heading: str = "uniform",
        max_range: float | None = None,
        position_unit: float | None = 100.0,
        observation: str = "scan",
    ):
        super().__init__(reward_type=reward_type, distance_threshold=distance_threshold, render_mode=render_mode)
        self._check_arguments(
            map_size, obstacles, n_beams, move_step, length_scale, start, goal_heading, max_range, position_unit
        )
        choice("observation", observation, self.OBSERVATIONS)
        self.start, self.goal_heading_reading, self.max_range, self.observation = start, goal_heading, max_range, observation
        self.map_size = map_size
        self.bounds = np.array([0.0, 0.0, map_size, map_size])
        self.obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 4)
        self._check_free_space(obstacles)
        self.beam_offsets = 2 * np.pi * np.arange(n_beams) / n_beams
        self.move_step = move_step
        self.length_scale = length_scale
        self.position_unit = length_scale if position_unit is None else position_unit
        longest = self.longest_beam(map_size, max_range)
        box = spaces.Box(0.0, longest / length_scale, shape=(n_beams,), dtype=np.float32)
        if observation == "pose":
            high = np.array([map_size / length_scale] * 2 + [1, 1], dtype=np.float32)
            box = spaces.Box(np.array([0, 0, -1, -1], dtype=np.float32), high, dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(5)
        self.position, self.heading_index = np.full(2, map_size / 2), 0
        self.goal_position, self.goal_heading = np.full(2, map_size / 2), 0.0
        self.goal_scan = np.zeros(n_beams, dtype=np.float32)

    @staticmethod
    def longest_beam(map_size: float, max_range: float | None) -> float:
        """The longest beam in map units: the map's diagonal, or ``max_range`` where shorter."""
        return map_size * np.sqrt(2) if max_range is None else min(max_range, map_size * np.sqrt(2))

    def _check_arguments(
        self, map_size, obstacles, n_beams, move_step, length_scale, start, goal_heading, max_range, position_unit
    ) -> None:
        choice("start", start, self.STARTS)
        choice("goal_heading", goal_heading, self.GOAL_HEADINGS)
        observation_bound("map_size", map_size)
        rectangles("obstacles", obstacles, 0.0, map_size, reason="so that they lie on the map")
        integer("n_beams", n_beams, 1)
        number("move_step", move_step, 0.0, map_size, low_open=True, high_open=True, reason="so that a move fits in the map")
        positive("max_range", max_range, optional=True)
        positive("position_unit", position_unit, optional=True)
        positive("length_scale", length_scale)
        smallest = self.longest_beam(map_size, max_range) / FLOAT32_MAX
        number("length_scale", length_scale, smallest, reason="so that float32 scans (beam / length_scale) stay finite")

    def _check_free_space(self, obstacles) -> None:
        """Refuse obstacles that cover the whole map, and a central start inside an obstacle."""
        if uncovered_area(self.obstacles, self.bounds) <= 0:
            raise refuse("obstacles", f"rectangles that leave part of the map [0, {self.map_size:g}]^2 free", obstacles)
        if self.start == "center" and not self.is_free(np.full(2, self.map_size / 2)):
            raise refuse(
                "start",
                f"'uniform' where obstacles cover the map's centre ({self.map_size / 2:g}, {self.map_size / 2:g})",
                self.start,
            )

    @staticmethod
    def heading_of(heading_index: int) -> float:
        return (heading_index % 4) * QUARTER_TURN

    @property
    def heading(self) -> float:
        return self.heading_of(self.heading_index)

    @property
    def goal_heading_index(self) -> int:
        """The quarter heading nearest the goal's (the goal's own with ``goal_heading="quarter"``)."""
        return int(np.round(self.goal_heading / QUARTER_TURN)) % 4

    @goal_heading_index.setter
    def goal_heading_index(self, index: int) -> None:
        self.goal_heading = self.heading_of(index)

    def ranges(self, position: np.ndarray, heading: float) -> np.ndarray:
        """Beam lengths in map units at a pose, beam 0 along the heading (at most ``max_range``)."""
        ranges = cast_rays(position, heading + self.beam_offsets, self.obstacles, self.bounds)
        return ranges if self.max_range is None else np.minimum(ranges, self.max_range)

    def scan(self, position: np.ndarray, heading: float) -> np.ndarray:
        return (self.ranges(position, heading) / self.length_scale).astype(np.float32)

    def reading(self, position: np.ndarray, heading: float) -> np.ndarray:
        """What the agent observes at a pose: the scan, or with ``observation="pose"`` the pose itself."""
        if self.observation == "scan":
            return self.scan(position, heading)
        return np.array([*(position / self.length_scale), np.cos(heading), np.sin(heading)], dtype=np.float32)

    @property
    def map_extent(self) -> tuple[float, float]:
        """(low, high) of both map coordinates."""
        return 0.0, self.map_size

    def goal_at(self, position: np.ndarray, heading_index: int = 0) -> np.ndarray:
        """The goal of standing at ``position`` with heading ``heading_index`` * pi/2: what is observed there."""
        return self.reading(np.asarray(position, dtype=float), self.heading_of(heading_index))

    def is_free(self, position: np.ndarray) -> bool:
        inside_map = bool(np.all((position > 0) & (position < self.map_size)))
        low, high = self.obstacles[:, :2], self.obstacles[:, 2:]
        in_obstacle = bool(np.any(np.all((position >= low) & (position <= high), axis=1)))
        return inside_map and not in_obstacle

    def _sample_free_pose(self) -> tuple[np.ndarray, int]:
        def draw() -> np.ndarray:
            return self.np_random.uniform(0.0, self.map_size, size=2)

        arguments = f"map_size={self.map_size!r}, obstacles={self.obstacles.tolist()!r}"
        position = rejection_sample(draw, self.is_free, "free pose of LidarNavEnv", arguments)
        return position, int(self.np_random.integers(4))

    def _observation(self) -> dict[str, np.ndarray]:
        seen = self.reading(self.position, self.heading)
        return {"observation": seen, "achieved_goal": seen.copy(), "desired_goal": self.goal_scan.copy()}

    def _extra_distances(self) -> dict[str, float]:
        return {
            "position_distance": float(np.linalg.norm(self.position - self.goal_position) / self.position_unit),
            "orientation_distance": wrapped_angle_difference(self.heading, self.goal_heading),
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.position, self.heading_index = self._sample_free_pose()
        if self.start == "center":  # drawn all the same, so that both readings meet the same goals per seed
            self.position, self.heading_index = np.full(2, self.map_size / 2), 0
        self.goal_position, goal_heading_index = self._sample_free_pose()
        self.goal_heading = self.heading_of(goal_heading_index)
        if self.goal_heading_reading == "uniform":
            self.goal_heading = float(self.np_random.uniform(0.0, 2 * np.pi))
        self.goal_scan = self.reading(self.goal_position, self.goal_heading)  # the goal's scan (or pose)
        return self._reset_result()

    def clearance(self, heading_index: int) -> float:
        """Free length in map units from the agent along a heading, to the first obstacle or the border."""
        return float(cast_rays(self.position, self.heading_of(heading_index), self.obstacles, self.bounds)[0])

    def _try_move(self, heading_index: int) -> None:
        """Move ``move_step`` along a heading unless an obstacle or the border is hit on the way."""
        if self.clearance(heading_index) > self.move_step:
            self.position = self.position + self.move_step * HEADING_VECTORS[heading_index % 4]

    def step(self, action):
        action = self._checked_action(action)
        if action == FORWARD:
            self._try_move(self.heading_index)
        elif action == BACKWARD:
            self._try_move(self.heading_index + 2)
        elif action == TURN_RIGHT:
            self.heading_index = (self.heading_index - 1) % 4
        elif action == TURN_LEFT:
            self.heading_index = (self.heading_index + 1) % 4
        return self._step_result()

    def _draw_pose(self, canvas: Canvas, position, heading: float, color) -> None:
        tip = position + 9.0 * np.array([np.cos(heading), np.sin(heading)])
        canvas.segment(position, tip, 2.5, color)

    def _canvas(self) -> Canvas:
        return Canvas(0.0, self.map_size)

    def draw(self, canvas: Canvas) -> None:
        for x0, y0, x1, y1 in self.obstacles:
            canvas.rect(x0, y0, x1, y1, GREY)
        angles = self.heading + self.beam_offsets
        for angle, length in zip(angles, self.ranges(self.position, self.heading), strict=True):
            end = self.position + length * np.array([np.cos(angle), np.sin(angle)])
            canvas.segment(self.position, end, 0.8, BLUE)
        canvas.star(self.goal_position, 9.0, GREEN)
        self._draw_pose(canvas, self.goal_position, self.goal_heading, GREEN)
        canvas.disc(self.position, 5.0, RED)
        self._draw_pose(canvas, self.position, self.heading, RED)


def headings_towards(env: LidarNavEnv, delta: np.ndarray) -> list[int]:
    """Heading indices along the axes on which ``delta`` exceeds half a move, the larger offset first."""
    axes = [axis for axis in np.argsort(-np.abs(delta)) if abs(delta[axis]) > env.move_step / 2]
    return [(0 if delta[axis] > 0 else 2) + axis for axis in axes]


def lidar_straight_line(env: LidarNavEnv, obs: dict[str, np.ndarray]) -> int:
    """Scripted policy: drive along an axis towards the goal position using the true pose (the larger offset
    first, the other when an obstacle blocks it), then turn to the goal heading."""
    headings = headings_towards(env, env.goal_position - env.position)
    clear = [heading for heading in headings if env.clearance(heading) > env.move_step]
    wanted = (clear or headings or [env.goal_heading_index])[0]
    turn = (wanted - env.heading_index) % 4
    if headings and turn in (0, 2):
        return FORWARD if turn == 0 else BACKWARD
    return TURN_ACTIONS[turn]


LIDAR_NAV_ENTRY = EnvEntry(
    id="sb3_gcslnf/LidarNav-v0",
    entry_point="sb3_gcslnf.envs.lidar_nav:LidarNavEnv",
    max_episode_steps=50,
    table_metrics=("orientation_distance", "position_distance"),
    scripted_policy=lidar_straight_line,
    scripted_policy_name="straight line (true pose)",
)
