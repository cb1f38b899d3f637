"""Point-mass navigation (paper section 5.1.1).

Position in [-1, 1]^2; five actions up / down / left / right / stay; each step
moves 0.05 plus N(0, 0.01^2) noise per coordinate; start and goal uniform;
horizon T = 50 (set by the registration's ``max_episode_steps``). The scripted
policy :func:`straight_line` heads straight for the goal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_gcslnf.envs.arguments import non_negative, observation_bound, positive, rejection_sample
from sb3_gcslnf.envs.canvas import GREEN, RED, Canvas
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.registry import EnvEntry

# Action indices, in the paper's order.
UP, DOWN, LEFT, RIGHT, STAY = range(5)
MOVES = np.array([[0.0, 1.0], [0.0, -1.0], [-1.0, 0.0], [1.0, 0.0], [0.0, 0.0]])


class PointMassEnv(GoalEnv):
    """The agent moves a point on a square map towards a goal point.

    :param step_size: length of one move (0.05 in the paper; finite, > 0).
    :param noise_std: standard deviation of the Gaussian noise added per coordinate and step (0.01; finite, >= 0).
    :param bound: the map is ``[-bound, bound]^2`` (finite, > 0).
    """

    ACTION_RIGHT = RIGHT

    def __init__(
        self,
        step_size: float = 0.05,
        noise_std: float = 0.01,
        bound: float = 1.0,
        reward_type: str = "sparse",
        distance_threshold: float = 0.05,
        render_mode: str | None = None,
    ):
        super().__init__(reward_type=reward_type, distance_threshold=distance_threshold, render_mode=render_mode)
        positive("step_size", step_size)
        non_negative("noise_std", noise_std)
        observation_bound("bound", bound)
        self.step_size = step_size
        self.noise_std = noise_std
        self.bound = bound
        box = spaces.Box(-bound, bound, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(len(MOVES))
        self.position = np.zeros(2)
        self.goal = np.zeros(2)

    def is_free(self, position: np.ndarray) -> bool:
        """Whether the agent may stand at ``position``; obstacles and walls override this."""
        return True

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        """A move is refused (the agent stays) when it ends in a blocked place."""
        return self.is_free(end)

    @property
    def map_extent(self) -> tuple[float, float]:
        """(low, high) of both map coordinates."""
        return -self.bound, self.bound

    def goal_at(self, position: np.ndarray) -> np.ndarray:
        """The goal of standing at ``position`` (the position itself)."""
        return np.asarray(position, dtype=np.float32)

    def shortest_path_lengths(self, goals: np.ndarray, other_goals: np.ndarray) -> np.ndarray:
        """Length of the shortest free path between each pair of positions, shape (N,) for (N, 2) arrays:
        the straight line on the open map; obstacles and walls override this."""
        return np.linalg.norm(np.asarray(goals) - np.asarray(other_goals), axis=-1)

    def free_space_arguments(self) -> str:
        """The arguments that shape the free space, as the error of a sampler that finds none names them."""
        return f"bound={self.bound!r}"

    def _sample_free_position(self) -> np.ndarray:
        def draw() -> np.ndarray:
            return self.np_random.uniform(-self.bound, self.bound, size=2)

        return rejection_sample(draw, self.is_free, f"free position of {type(self).__name__}", self.free_space_arguments())

    def _observation(self) -> dict[str, np.ndarray]:
        position = self.position.astype(np.float32)
        return {"observation": position, "achieved_goal": position.copy(), "desired_goal": self.goal.astype(np.float32)}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.position = self._sample_free_position()
        self.goal = self._sample_free_position()
        return self._reset_result()

    def step(self, action):
        move = MOVES[self._checked_action(action)] * self.step_size + self.np_random.normal(0.0, self.noise_std, size=2)
        target = np.clip(self.position + move, -self.bound, self.bound)
        if self.is_move_allowed(self.position, target):
            self.position = target
        return self._step_result()

    def draw_map(self, canvas: Canvas) -> None:
        """Obstacles and walls; the open map draws nothing."""

    def _canvas(self) -> Canvas:
        return Canvas(-self.bound, self.bound)

    def draw(self, canvas: Canvas) -> None:
        self.draw_map(canvas)
        canvas.star(self.goal, 0.08 * self.bound, GREEN)
        canvas.disc(self.position, 0.04 * self.bound, RED)


def move_towards(delta: np.ndarray, tolerance: float) -> int:
    """The move along the axis with the larger offset ``delta``; STAY when that offset is under ``tolerance``."""
    axis = int(np.argmax(np.abs(delta)))
    if abs(delta[axis]) < tolerance:
        return STAY
    if axis == 0:
        return RIGHT if delta[0] > 0 else LEFT
    return UP if delta[1] > 0 else DOWN


def straight_line(env: PointMassEnv, obs: dict[str, np.ndarray]) -> int:
    """Scripted policy: move straight towards the goal (blind to walls and the disc, so it stalls at them)."""
    return move_towards(obs["desired_goal"] - obs["achieved_goal"], env.step_size / 2)


POINT_MASS_ENTRY = EnvEntry(
    id="sb3_gcslnf/PointMass-v0",
    entry_point="sb3_gcslnf.envs.point_mass:PointMassEnv",
    max_episode_steps=50,
    table_metrics=("distance",),
    scripted_policy=straight_line,
    scripted_policy_name="straight line",
    initial_bias_action=RIGHT,
)
