"""Base class of the paper's goal environments (paper section 5.1).

Every environment has a Dict observation (``observation``, ``achieved_goal``,
``desired_goal``), a vectorised ``compute_reward`` and reports
``info["is_success"]`` and ``info["distance"]`` (the physical distance the
paper's tables report), plus environment-specific ``*_distance`` keys.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from sb3_gcslnf.envs.actions import checked_action
from sb3_gcslnf.envs.canvas import Canvas

REWARD_TYPES = ("sparse", "l2", "inverse_l2")


class GoalEnv(gym.Env):
    """A goal env whose reward is a function of (achieved_goal, desired_goal) only.

    :param reward_type: ``"sparse"`` (0 on success, -1 otherwise), ``"l2"``
        (-||ag - g||, the paper's HER DQN) or ``"inverse_l2"``
        (1 / (1 + ||ag - g||), the paper's HER A2C).
    :param distance_threshold: goal-space distance under which an episode counts as a success.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, reward_type: str = "sparse", distance_threshold: float = 0.05, render_mode: str | None = None):
        if reward_type not in REWARD_TYPES:
            raise ValueError(f"reward_type must be one of {REWARD_TYPES}, got {reward_type!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.reward_type = reward_type
        self.distance_threshold = distance_threshold
        self.render_mode = render_mode

    @staticmethod
    def goal_distance(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
        """Euclidean distance over the last axis; works on single goals and batches."""
        return np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> np.ndarray:
        """Reward of each (achieved, desired) pair; vectorised over leading axes."""
        distance = self.goal_distance(achieved_goal, desired_goal)
        if self.reward_type == "sparse":
            return -(distance > self.distance_threshold).astype(np.float32)
        if self.reward_type == "l2":
            return -distance.astype(np.float32)
        return (1.0 / (1.0 + distance)).astype(np.float32)

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> bool:
        """Episodes run for their full horizon T (the paper's fixed trajectory length)."""
        return False

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> bool:
        """The horizon is enforced by the ``TimeLimit`` wrapper given at registration."""
        return False

    def _checked_action(self, action: Any) -> Any:
        """``action`` as ``step`` uses it; a ValueError when it lies outside the action space."""
        return checked_action(self.action_space, action, type(self).__name__)

    def render(self) -> np.ndarray | None:
        """The current state as an RGB array (``render_mode="rgb_array"``), else None."""
        if self.render_mode != "rgb_array":
            return None
        canvas = self._canvas()
        self.draw(canvas)
        return canvas.image

    # Subclasses provide these.
    def _canvas(self) -> Canvas:
        """A blank canvas spanning the map."""
        raise NotImplementedError

    def draw(self, canvas: Canvas) -> None:
        """Draw the map, the goal and the agent on ``canvas``."""
        raise NotImplementedError

    def _observation(self) -> dict[str, np.ndarray]:
        raise NotImplementedError

    def _extra_distances(self) -> dict[str, float]:
        """Physical distances besides the goal-space one (e.g. ``puck_distance``)."""
        return {}

    def _info(self) -> dict[str, Any]:
        obs = self._observation()
        distance = float(self.goal_distance(obs["achieved_goal"], obs["desired_goal"]))
        info = {"is_success": float(distance < self.distance_threshold), "distance": distance}
        info.update(self._extra_distances())
        return info

    def _step_result(self) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        obs = self._observation()
        info = self._info()
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info))
        return obs, reward, False, False, info
