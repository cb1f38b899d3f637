"""Small goal envs for the tests: a continuous point mass and deliberately broken variants."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_gcslnf.envs import GoalEnv


class ContinuousPointEnv(GoalEnv):
    """Point in [-1, 1]^2 moved by 0.1 * action, action in [-1, 1]^2; horizon 20."""

    def __init__(self, horizon: int = 20, action_scale: float = 1.0):
        super().__init__(distance_threshold=0.1)
        box = spaces.Box(-1, 1, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Box(-action_scale, action_scale, shape=(2,), dtype=np.float32)
        self.action_scale = action_scale
        self.horizon = horizon

    def _observation(self):
        p = self.position.astype(np.float32)
        return {"observation": p, "achieved_goal": p.copy(), "desired_goal": self.goal.astype(np.float32)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.position, self.goal = self.np_random.uniform(-1, 1, size=(2, 2))
        self.steps = 0
        return self._observation(), self._info()

    def step(self, action):
        self.position = np.clip(self.position + 0.1 * np.asarray(action) / self.action_scale, -1, 1)
        self.steps += 1
        obs, reward, terminated, _, info = self._step_result()
        return obs, reward, terminated, self.steps >= self.horizon, info


class NoComputeRewardEnv(gym.Env):
    """Dict goal observation but no compute_reward method."""

    def __init__(self):
        box = spaces.Box(-1, 1, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(5)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self.observation_space.sample(), {}

    def step(self, action):
        return self.observation_space.sample(), 0.0, False, False, {}


class ScalarRewardEnv(NoComputeRewardEnv):
    """compute_reward works only on one pair of goals."""

    def compute_reward(self, achieved_goal, desired_goal, info):
        return -float(np.dot(achieved_goal, desired_goal))  # raises on (batch, goal_dim) arrays


class WrongShapeRewardEnv(NoComputeRewardEnv):
    """compute_reward returns one number for a whole batch."""

    def compute_reward(self, achieved_goal, desired_goal, info):
        return np.float32(-np.linalg.norm(achieved_goal - desired_goal))


class MultiDiscreteGoalEnv(ContinuousPointEnv):
    def __init__(self):
        super().__init__()
        self.action_space = spaces.MultiDiscrete([3, 3])


class NaNAfterStepsEnv(ContinuousPointEnv):
    """Returns a NaN observation from step 5 on."""

    def __init__(self):
        super().__init__()
        self.action_space = spaces.Discrete(5)

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(np.zeros(2))
        if self.steps >= 5:
            obs["observation"] = np.full(2, np.nan, dtype=np.float32)
        return obs, reward, terminated, truncated, info


class MatrixGoalEnv(ContinuousPointEnv):
    """The continuous point's start and goal, with (2, 2) matrices as observation and goals (the position in row 0,
    its negation in row 1) and five discrete moves of 0.1; horizon 20 (no TimeLimit spec: truncation by the env)."""

    MOVES = np.array([[0.0, 0.1], [0.0, -0.1], [-0.1, 0.0], [0.1, 0.0], [0.0, 0.0]])

    def __init__(self, horizon: int = 20):
        super().__init__(horizon=horizon)
        box = spaces.Box(-1, 1, shape=(2, 2), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(5)

    @staticmethod
    def goal_distance(achieved_goal, desired_goal):
        return np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=(-2, -1))

    def _observation(self):
        matrix = np.stack([self.position, -self.position]).astype(np.float32)
        goal = np.stack([self.goal, -self.goal]).astype(np.float32)
        return {"observation": matrix, "achieved_goal": matrix.copy(), "desired_goal": goal}

    def step(self, action):
        return super().step(self.MOVES[self._checked_action(action)] * 10)  # the point moves by 0.1 * action


class ImageGoalEnv(MatrixGoalEnv):
    """Observations and goals are (8, 8, 3) uint8 images."""

    def __init__(self):
        super().__init__()
        image = spaces.Box(0, 255, shape=(8, 8, 3), dtype=np.uint8)
        self.observation_space = spaces.Dict({"observation": image, "achieved_goal": image, "desired_goal": image})


class ShiftedPointEnv(ContinuousPointEnv):
    """The continuous point with every observation and goal shifted by +50, with 5 discrete moves: raw values
    lie far from the normalised scale, so a mix-up of the two shows."""

    SHIFT = 50.0

    def __init__(self):
        super().__init__()
        box = spaces.Box(49, 51, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(5)

    def _observation(self):
        return {key: value + np.float32(self.SHIFT) for key, value in super()._observation().items()}

    def step(self, action):
        return super().step(MatrixGoalEnv.MOVES[self._checked_action(action)] * 10)


class NoInfoGoalEnv(gym.Env):
    """A point in [-1, 1]^2 moved by 0.1 * action toward a goal, as a user's own goal env may be: the three goal keys
    and a vectorised sparse ``compute_reward`` (0 within ``distance_threshold`` of the goal, else -1), and an empty
    ``info`` at every step (no distance, no success); truncated after ``horizon`` steps.

    :param horizon: steps per episode.
    :param reward_type: ``"sparse"``, or ``"dense"`` (r = -||ag - g||, no success threshold).
    """

    distance_threshold = 0.3

    def __init__(self, horizon: int = 20, reward_type: str = "sparse"):
        box = spaces.Box(-1, 1, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Box(-1, 1, shape=(2,), dtype=np.float32)
        self.horizon, self.reward_type = horizon, reward_type

    def compute_reward(self, achieved_goal, desired_goal, info):
        distance = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        if self.reward_type == "sparse":
            return -(distance > self.distance_threshold).astype(np.float32)
        return -distance.astype(np.float32)

    def _observation(self):
        p = self.position.astype(np.float32)
        return {"observation": p, "achieved_goal": p.copy(), "desired_goal": self.goal.astype(np.float32)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.position, self.goal = self.np_random.uniform(-1, 1, size=(2, 2))
        self.steps = 0
        return self._observation(), {}

    def step(self, action):
        self.position = np.clip(self.position + 0.1 * np.clip(action, -1, 1), -1, 1)
        self.steps += 1
        obs = self._observation()
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], {}))
        return obs, reward, False, self.steps >= self.horizon, {}


class NoGoalEnv(gym.Env):
    """A Dict observation without ``achieved_goal``/``desired_goal``, an empty ``info`` and no ``compute_reward``:
    nothing to read a final distance or a success from; episodes of 5 steps."""

    def __init__(self):
        self.observation_space = spaces.Dict({"observation": spaces.Box(-1, 1, shape=(2,), dtype=np.float32)})
        self.action_space = spaces.Box(-1, 1, shape=(2,), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.steps = 0
        return self.observation_space.sample(), {}

    def step(self, action):
        self.steps += 1
        return self.observation_space.sample(), 0.0, False, self.steps >= 5, {}
