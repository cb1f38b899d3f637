"""GCSL-NF on gymnasium-robotics' Fetch Reach under its own id, FetchReach-v4: the robot's gripper to a 3-d goal.

The task as gymnasium-robotics registers it (its sparse reward, which GCSL-NF never reads; T = 50). The evaluation
reads the final distance from the goals, ||achieved_goal - desired_goal||, and the success from the task's own
info['is_success'] (within 5 cm). --steps 20000 is the zoo's budget on the task (hyperparams/gcslnf.yml).

    pip install 'sb3-gcslnf[robotics]'
    python examples/fetch_reach.py [--steps 20000] [--episodes 50] [--seed 0]
"""

from __future__ import annotations

import argparse
import warnings

import gymnasium as gym

from sb3_gcslnf import GCSLNF, configure_torch_for_small_networks, evaluate_final_distance
from sb3_gcslnf.extras import require


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000, help="env steps of training")
    parser.add_argument("--episodes", type=int, default=50, help="greedy episodes of evaluation")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    configure_torch_for_small_networks(1)  # one thread, denormals flushed: the fast settings for these networks
    gym.register_envs(require("gymnasium_robotics", "robotics"))  # importing it registers its tasks
    warnings.filterwarnings("ignore", message=".*reports no \\*distance in info")  # expected: read from the goals
    model = GCSLNF("MultiInputPolicy", "FetchReach-v4", seed=args.seed)
    model.learn(args.steps)
    final = evaluate_final_distance(model, gym.make("FetchReach-v4"), n_episodes=args.episodes, seed=1000)
    print(
        f"GCSL-NF on FetchReach-v4, {args.steps} env steps: final distance {final['distance'].mean():.3f} "
        f"+- {final['distance'].std():.3f}, success rate {final['is_success'].mean():.2f} "
        f"over {args.episodes} greedy episodes"
    )


if __name__ == "__main__":
    main()
