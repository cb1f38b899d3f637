"""A goal env of your own, written from scratch, trained with GCSL-NF and evaluated by the final distance to the goal.

The env is a point in the square [-1, 1]^2 that moves by its action, with a random goal: a Gymnasium Env with a Dict
observation (observation, achieved_goal, desired_goal) under a time limit. It needs no reward and no info keys:
GCSL-NF learns from the goals it reaches, and evaluate_final_distance reads the distance from the final
observation's goals, ||achieved_goal - desired_goal||. (The baselines rewarded by the env, W-GCSL and SB3's HER,
would need a vectorised compute_reward(achieved_goal, desired_goal, info) beside it.)

    python examples/goal_env_from_scratch.py [--steps 6000] [--episodes 50] [--seed 0]
"""

from __future__ import annotations

import argparse
import warnings

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_gcslnf import GCSLNF, configure_torch_for_small_networks, evaluate_final_distance


class PointGoalEnv(gym.Env):
    """A point in [-1, 1]^2 that moves by 0.1 x its action; the goal is a random point of the square."""

    def __init__(self):
        square = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Dict(observation=square, achieved_goal=square, desired_goal=square)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def _observation(self):
        return {"observation": self.point.copy(), "achieved_goal": self.point.copy(), "desired_goal": self.goal.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.point, self.goal = self.np_random.uniform(-1.0, 1.0, size=(2, 2)).astype(np.float32)
        return self._observation(), {}

    def step(self, action):
        self.point = np.clip(self.point + 0.1 * np.clip(action, -1.0, 1.0), -1.0, 1.0).astype(np.float32)
        return self._observation(), 0.0, False, False, {}  # no reward, never terminated: the time limit ends it


def make_env() -> gym.Env:
    return gym.wrappers.TimeLimit(PointGoalEnv(), max_episode_steps=30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=6_000, help="env steps of training")
    parser.add_argument("--episodes", type=int, default=50, help="greedy episodes of evaluation")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    configure_torch_for_small_networks(1)  # one thread, denormals flushed: the fast settings for these networks
    warnings.filterwarnings("ignore", message=".*reports no \\*distance in info")  # expected: read from the goals
    model = GCSLNF("MultiInputPolicy", make_env(), seed=args.seed)
    before = evaluate_final_distance(model, make_env(), n_episodes=args.episodes, seed=1000)["distance"]
    model.learn(args.steps)
    after = evaluate_final_distance(model, make_env(), n_episodes=args.episodes, seed=1000)["distance"]
    print(
        f"GCSL-NF on a point goal env of its own, {args.steps} env steps: final distance {after.mean():.3f} "
        f"+- {after.std():.3f} over {args.episodes} greedy episodes (before training: {before.mean():.3f})"
    )


if __name__ == "__main__":
    main()
