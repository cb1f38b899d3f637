"""Train GCSL-NF on point mass for a few thousand steps and print the final distance to the goal.

No reward is used. A random policy ends about 1.05 from its goal, a straight-line script
0.026 (reproduction/benchmarks/results/envs_bounds.md); the paper reports 0.085 after full training.

    python examples/train_point_mass.py [--steps 5000] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

from sb3_gcslnf import GCSLNF, configure_torch_for_small_networks, evaluate_final_distance


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    configure_torch_for_small_networks(1)  # one torch thread per process, denormals flushed (getting started says why)
    model = GCSLNF("MultiInputPolicy", "sb3_gcslnf/PointMass-v0", seed=args.seed, verbose=0)
    start = time.perf_counter()
    model.learn(args.steps, progress_bar=True)
    seconds = time.perf_counter() - start
    final = evaluate_final_distance(model, gym.make("sb3_gcslnf/PointMass-v0"), n_episodes=100)
    print(
        f"GCSL-NF on point mass, {args.steps} env steps in {seconds:.0f} s ({args.steps / seconds:.0f} steps/s): "
        f"final distance {final['distance'].mean():.3f} +- {final['distance'].std():.3f}, "
        f"success rate {final['is_success'].mean():.2f} over 100 greedy episodes"
    )


if __name__ == "__main__":
    main()
