"""Fetch Reach / Fetch Push from gymnasium-robotics (paper section 5.4.2).

``make_fetch_reach`` and ``make_fetch_push`` wrap ``FetchReach-v4`` / ``FetchPush-v4``
with their default settings (state observations of 10 / 25 dims, 3-d goals,
the tasks' own vectorised ``compute_reward``) and add ``info["distance"]``
(= ||achieved_goal - desired_goal||, the number of the paper's table 4); Fetch
Push also reports ``gripper_object_distance``. The step budget is the tasks'
standard T = 50 (the registration's ``max_episode_steps``). Scripted policies:
:func:`fetch_reach` (proportional control) and :func:`fetch_push` (get behind
the block, then push).

gymnasium-robotics is imported only when an env is built; install it with
``pip install 'sb3-gcslnf[robotics]'`` (mujoco 3.3.7 to 3.11: newer mujoco
breaks Fetch's reset in gymnasium-robotics 1.4).

Rendering. ``render_mode="rgb_array"`` works on a machine without a display: on Linux, when
neither ``DISPLAY`` nor ``WAYLAND_DISPLAY`` is set and ``MUJOCO_GL`` is unset, building the env
sets ``MUJOCO_GL=egl`` (MuJoCo's headless OpenGL; it needs libEGL, e.g. ``apt install libegl1``;
set ``MUJOCO_GL=osmesa`` yourself for software rendering). A ``MUJOCO_GL`` you set is kept.
``render_mode="human"`` opens a GLFW window and needs a display: a desktop session, ``ssh -X``,
or a virtual one (``xvfb-run -a python -m rl_zoo3.enjoy ...``), with ``MUJOCO_GL`` unset or
``glfw``. Without a display GLFW fails with "X11: The DISPLAY environment variable is missing"
and then aborts the process (``glfwGetVideoMode: Assertion `monitor != NULL' failed``), so
building a human-mode Fetch env without ``DISPLAY`` / ``WAYLAND_DISPLAY`` on Linux raises a
RuntimeError that says so instead. rl-zoo3's ``enjoy --no-render`` needs no display at all.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import gymnasium as gym
import numpy as np

from sb3_gcslnf.envs.actions import checked_action
from sb3_gcslnf.envs.arguments import choice, instance, integer, positive, render_mode_choice
from sb3_gcslnf.envs.registry import EnvEntry


def _has_display() -> bool:
    """Whether a window can open: always off Linux, on Linux when an X11 or Wayland display is set."""
    return not sys.platform.startswith("linux") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _configure_opengl(env_id: str, render_mode: str | None) -> None:
    """Headless rgb_array rendering through EGL unless ``MUJOCO_GL`` is set; a clear error for human mode
    without a display (GLFW would abort the process)."""
    if _has_display():
        return
    if render_mode == "rgb_array":
        os.environ.setdefault("MUJOCO_GL", "egl")
    elif render_mode == "human":
        raise RuntimeError(
            f"{env_id} with render_mode='human' needs a display (DISPLAY or WAYLAND_DISPLAY is unset): run under a desktop"
            " session or `xvfb-run -a`, or use render_mode='rgb_array' (headless through MUJOCO_GL=egl)"
        )


# reward_type: the tasks' own "sparse" and "dense", and the package's name "l2" for "dense".
REWARD_TYPES = ("sparse", "dense", "l2")
RENDER_MODES = ("human", "rgb_array")  # the tasks' metadata["render_modes"]


def check_fetch_arguments(kwargs: dict[str, Any]) -> None:
    """A ValueError naming the first keyword argument of a Fetch task that the task would misread: an unknown
    ``reward_type`` (Fetch reads every value but "sparse" as dense) or ``render_mode``, a success radius that is not a
    finite number > 0, a frame size that is not a positive integer, a camera configuration that is not a dict.
    Unknown names are the task's TypeError."""
    if "distance_threshold" in kwargs:
        positive("distance_threshold", kwargs["distance_threshold"])
    if "reward_type" in kwargs:
        choice("reward_type", kwargs["reward_type"], REWARD_TYPES)
    render_mode_choice(kwargs.get("render_mode"), RENDER_MODES)
    for name in ("width", "height"):
        if name in kwargs:
            integer(name, kwargs[name], 1)
    if "default_camera_config" in kwargs:
        instance("default_camera_config", kwargs["default_camera_config"], dict)


def _make_robotics_env(env_id: str, **kwargs) -> gym.Env:
    check_fetch_arguments(kwargs)
    _configure_opengl(env_id, kwargs.get("render_mode"))
    try:
        import gymnasium_robotics
    except ImportError as error:
        raise ImportError(
            f"{env_id} needs gymnasium-robotics and mujoco: install the `robotics` extra, pip install 'sb3-gcslnf[robotics]'"
        ) from error
    gym.register_envs(gymnasium_robotics)
    if kwargs.get("reward_type") == "l2":  # the package's name for r = -||ag - g||, Fetch's "dense"
        kwargs["reward_type"] = "dense"
    # The bare env: the registration of the sb3_gcslnf id adds the time limit and checkers once.
    return gym.make(env_id, **kwargs).unwrapped


class FetchDistanceInfo(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Adds ``info["distance"]`` to a Fetch task, returns float rewards and forwards its vectorised
    ``compute_reward`` (Gymnasium 1.x wrappers do not forward attributes)."""

    def __init__(self, env: gym.Env):
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        """The task's own reward; vectorised over leading axes."""
        return self.env.unwrapped.compute_reward(achieved_goal, desired_goal, info)  # type: ignore[attr-defined]

    def _extra_distances(self, observation: dict[str, np.ndarray]) -> dict[str, float]:
        return {}

    def _with_distances(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> dict[str, Any]:
        """``info`` with the distances and, as after every step, ``is_success`` (Fetch's reset info lacks it)."""
        info = dict(info)
        achieved, desired = observation["achieved_goal"], observation["desired_goal"]
        info["distance"] = float(np.linalg.norm(achieved - desired))
        info.setdefault("is_success", float(self.env.unwrapped._is_success(achieved, desired)))  # type: ignore[attr-defined]
        info.update(self._extra_distances(observation))
        return info

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return observation, self._with_distances(observation, info)

    def step(self, action):
        action = checked_action(self.action_space, action, type(self.env.unwrapped).__name__)
        observation, reward, terminated, truncated, info = self.env.step(action)
        # Fetch returns its reward as a 0-d array; SB3's checker (and loggers) want a float.
        return observation, float(reward), terminated, truncated, self._with_distances(observation, info)


class FetchPushDistanceInfo(FetchDistanceInfo):
    """Also reports how far the gripper is from the block."""

    def _extra_distances(self, observation: dict[str, np.ndarray]) -> dict[str, float]:
        # Fetch observations start with the gripper position, then the object position.
        gripper, block = observation["observation"][:3], observation["observation"][3:6]
        return {"gripper_object_distance": float(np.linalg.norm(gripper - block))}


def make_fetch_reach(**kwargs) -> gym.Env:
    """``FetchReach-v4`` with distances in ``info``; kwargs go to the task (e.g. ``render_mode``, ``reward_type``:
    ``"sparse"``, or ``"dense"`` = ``"l2"`` = -||ag - g||)."""
    return FetchDistanceInfo(_make_robotics_env("FetchReach-v4", **kwargs))


def make_fetch_push(**kwargs) -> gym.Env:
    """``FetchPush-v4`` with distances in ``info``; kwargs go to the task (as for ``make_fetch_reach``)."""
    return FetchPushDistanceInfo(_make_robotics_env("FetchPush-v4", **kwargs))


def fetch_reach(env: gym.Env, obs: dict[str, np.ndarray]) -> np.ndarray:
    """Scripted policy: move the gripper towards the goal, proportionally to the offset."""
    return np.append(np.clip(10.0 * (obs["desired_goal"] - obs["observation"][:3]), -1, 1), 0.0).astype(np.float32)


def fetch_push(env: gym.Env, obs: dict[str, np.ndarray]) -> np.ndarray:
    """Scripted policy: rise, fly to behind the block (seen from the goal), descend, push towards the goal."""
    gripper, block, goal = obs["observation"][:3], obs["observation"][3:6], obs["desired_goal"]
    direction = (goal - block)[:2]
    if np.linalg.norm(direction) < 0.015:  # close enough: hold still
        return np.array([0.0, 0.0, 0.0, -1.0], dtype=np.float32)
    direction /= np.linalg.norm(direction)
    behind = block[:2] - 0.06 * direction
    if np.linalg.norm(gripper[:2] - behind) > 0.02:
        hover = block[2] + 0.05  # rise first, then fly over to the spot behind the block
        target = np.append(gripper[:2] if gripper[2] < hover - 0.02 else behind, hover)
    elif gripper[2] > block[2] + 0.01:
        target = np.append(behind, block[2])
    else:
        target = np.append(goal[:2] - 0.045 * direction, block[2])
    return np.append(np.clip(10.0 * (target - gripper), -1, 1), -1.0).astype(np.float32)


FETCH_REACH_ENTRY = EnvEntry(
    id="sb3_gcslnf/FetchReach-v0",
    entry_point="sb3_gcslnf.envs.fetch:make_fetch_reach",
    max_episode_steps=50,
    table_metrics=("distance",),
    scripted_policy=fetch_reach,
    scripted_policy_name="P controller",
    extra="robotics",
)
FETCH_PUSH_ENTRY = EnvEntry(
    id="sb3_gcslnf/FetchPush-v0",
    entry_point="sb3_gcslnf.envs.fetch:make_fetch_push",
    max_episode_steps=50,
    table_metrics=("distance",),
    scripted_policy=fetch_push,
    scripted_policy_name="behind, then push",
    extra="robotics",
)
