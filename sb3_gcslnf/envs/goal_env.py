"""Base class of the paper's goal environments (paper section 5.1).

Every environment has a Dict observation (``observation``, ``achieved_goal``,
``desired_goal``), a vectorised ``compute_reward`` and reports
``info["is_success"]`` and ``info["distance"]`` (the physical distance the
paper's tables report), plus environment-specific ``*_distance`` keys.

Rendering: ``render_mode="rgb_array"`` returns the canvas image of the map, goal and agent;
``render_mode="human"`` shows the same image in a pygame window (:mod:`sb3_gcslnf.envs.window`,
needs ``pip install pygame``) after every ``reset`` and ``step``, at ``metadata["render_fps"]``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from sb3_gcslnf.envs.actions import checked_action
from sb3_gcslnf.envs.arguments import choice, positive, render_mode_choice
from sb3_gcslnf.envs.canvas import Canvas
from sb3_gcslnf.envs.window import Window

REWARD_TYPES = ("sparse", "l2", "inverse_l2")


class GoalEnv(gym.Env):
    """A goal env whose reward is a function of (achieved_goal, desired_goal) only.

    :param reward_type: ``"sparse"`` (0 on success, -1 otherwise), ``"l2"``
        (-||ag - g||, the paper's HER DQN) or ``"inverse_l2"``
        (1 / (1 + ||ag - g||), the paper's HER A2C).
    :param distance_threshold: goal-space distance under which an episode counts as a success (finite, > 0).
    :param render_mode: None, ``"rgb_array"`` or ``"human"`` (a pygame window; ``reset`` and ``step``
        show their new state, as the Gymnasium API asks).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(self, reward_type: str = "sparse", distance_threshold: float = 0.05, render_mode: str | None = None):
        choice("reward_type", reward_type, REWARD_TYPES)
        positive("distance_threshold", distance_threshold)
        render_mode_choice(render_mode, self.metadata["render_modes"])
        self.reward_type = reward_type
        self.distance_threshold = distance_threshold
        self.render_mode = render_mode
        self.window = Window(type(self).__name__, self.metadata["render_fps"]) if render_mode == "human" else None
        self._frame_shown = False  # whether the window shows the current state (human mode)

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
        """The current state as an (H, W, 3) uint8 array in ``"rgb_array"`` mode; in ``"human"`` mode
        shows it in the window and returns None (a state already shown is not shown again, so SB3's
        ``VecEnv.render("human")`` after each step does not halve the frame rate); None without a render mode."""
        if self.render_mode == "rgb_array":
            return self._frame()
        if self.render_mode == "human":
            self._show()
        return None

    def close(self) -> None:
        """Close the window of human mode."""
        if self.window is not None:
            self.window.close()
        super().close()

    def _frame(self) -> np.ndarray:
        """The current state drawn on a fresh canvas."""
        canvas = self._canvas()
        self.draw(canvas)
        return canvas.image

    def _show(self) -> None:
        """Show the current state in the window unless it shows it already."""
        assert self.window is not None
        if self._frame_shown:
            self.window.process_events()
            return
        self.window.show(self._frame())
        self._frame_shown = True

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

    def _reset_result(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """What ``reset`` returns; in human mode the new state is shown first."""
        self._show_new_state()
        return self._observation(), self._info()

    def _step_result(self) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """What ``step`` returns; in human mode the new state is shown first."""
        self._show_new_state()
        obs = self._observation()
        info = self._info()
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info))
        return obs, reward, False, False, info

    def _show_new_state(self) -> None:
        if self.render_mode == "human":
            self._frame_shown = False
            self.render()
