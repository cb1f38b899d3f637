"""Checks that an environment is a usable goal env, with errors that name the problem."""

from __future__ import annotations

from collections.abc import Iterable
from typing import cast

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.preprocessing import is_image_space
from stable_baselines3.common.vec_env import VecEnv, VecFrameStack, unwrap_vec_wrapper

from sb3_gcslnf.common.episode_buffer import GOAL_KEYS


def check_observation_space(observation_space: spaces.Space) -> None:
    if not isinstance(observation_space, spaces.Dict):
        raise ValueError(
            f"a goal env needs a Dict observation space with keys {', '.join(map(repr, GOAL_KEYS))}; got {observation_space}"
        )
    missing = [key for key in GOAL_KEYS if key not in observation_space.spaces]
    if missing:
        raise ValueError(
            f"the observation space lacks the goal key(s) {', '.join(map(repr, missing))}; "
            f"it has {', '.join(map(repr, observation_space.spaces))}"
        )
    for key in GOAL_KEYS:
        if not isinstance(observation_space[key], spaces.Box):
            raise ValueError(f"observation key {key!r} must be a Box space, got {observation_space[key]}")
        if is_image_space(observation_space[key], check_channels=False):
            raise ValueError(
                f"observation key {key!r} is an image ({observation_space[key]}): the networks here are MLPs on "
                "flat vectors (SB3 would transpose and rescale images silently); encode images to vectors first"
            )
    if observation_space["achieved_goal"].shape != observation_space["desired_goal"].shape:
        raise ValueError(
            "achieved_goal and desired_goal must have the same shape, got "
            f"{observation_space['achieved_goal'].shape} and {observation_space['desired_goal'].shape}"
        )


def check_action_space(action_space: spaces.Space, supported: Iterable[type[spaces.Space]], algorithm: str) -> None:
    supported = tuple(supported)
    if not isinstance(action_space, supported):
        names = " or ".join(space.__name__ for space in supported)
        raise ValueError(f"{algorithm} supports {names} action spaces; got {action_space}")
    if isinstance(action_space, spaces.Box) and len(action_space.shape) != 1:
        raise ValueError(f"{algorithm} needs a one-dimensional Box action space; got shape {action_space.shape}")
    if isinstance(action_space, spaces.Discrete) and action_space.start != 0:
        raise ValueError(f"{algorithm} needs Discrete actions starting at 0; got start={action_space.start}")


def check_action_noise(action_noise: object, action_space: spaces.Space) -> None:
    """Refuse an SB3 action noise whose mean has another shape than the Box actions (read from its ``_mu``, which
    SB3's normal and Ornstein-Uhlenbeck noises keep; drawing a sample would move the noise's random state)."""
    mean = getattr(action_noise, "_mu", None)
    if mean is not None and isinstance(action_space, spaces.Box) and np.shape(mean) != action_space.shape:
        raise ValueError(f"action_noise has shape {np.shape(mean)}, the actions {action_space.shape}: build it for those")


def check_compute_reward(env: VecEnv, algorithm: str = "this algorithm", batch_size: int = 3) -> None:
    """``compute_reward`` must exist and map (batch, goal_dim) goals to (batch,) rewards in one call."""
    if not env.has_attr("compute_reward"):
        raise ValueError(
            f"{algorithm} needs a compute_reward(achieved_goal, desired_goal, info) method of the env for its rewards; "
            "this env has none (GCSLNF, GCSL and ContrastiveRL learn without one)"
        )
    goal_space = cast(spaces.Dict, env.observation_space)["achieved_goal"]  # checked by check_observation_space
    achieved = np.stack([goal_space.sample() for _ in range(batch_size)])
    desired = np.stack([goal_space.sample() for _ in range(batch_size)])
    infos = np.array([{} for _ in range(batch_size)])
    try:
        reward = env.env_method("compute_reward", achieved, desired, infos, indices=[0])[0]
    except Exception as error:
        raise ValueError(
            f"compute_reward must accept batches of goals, shape {achieved.shape}; calling it failed: {error!r}"
        ) from error
    if np.shape(reward) != (batch_size,):
        raise ValueError(
            f"compute_reward must be vectorised: goals of shape {achieved.shape} gave a reward of shape "
            f"{np.shape(reward)}, expected ({batch_size},)"
        )


def check_no_frame_stack(env: VecEnv) -> None:
    """Stacked frames stack the goals too: ``compute_reward`` and relabelling would see several goals at once."""
    if unwrap_vec_wrapper(env, VecFrameStack) is not None:
        raise ValueError(
            "frame stacking (VecFrameStack, rl-zoo3's frame_stack) is not supported on goal envs: it stacks "
            "achieved and desired goals too, so compute_reward and hindsight relabelling no longer see one goal"
        )


def check_goal_env(
    env: VecEnv, supported_action_spaces: Iterable[type[spaces.Space]], algorithm: str, reads_reward: bool = True
) -> None:
    """Every check above, on a vectorised env; ``compute_reward``'s only where the algorithm ``reads_reward``."""
    check_no_frame_stack(env)
    check_observation_space(env.observation_space)
    check_action_space(env.action_space, supported_action_spaces, algorithm)
    if reads_reward:
        check_compute_reward(env, algorithm)
