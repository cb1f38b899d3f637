"""Why GCSL-NF's car ends with speed left: does it arrive and keep moving, and do its goals ever stand still?

Trains GCSL-NF with its defaults on the car point mass, then reports:
- over the states stored in its replay buffer (the pool hindsight goals are drawn from, eq. 1), the share
  whose speed is below 0.02 and 0.05, beside the desired goals' speed, always 0;
- over greedy episodes (fixed seeds), the mean distance to the goal position and the speed every 10 steps, and
  the share of episodes that end within 0.1 of the goal but faster than 0.05 (arrived, still moving);
- the same rollouts for the PD controller of ``envs_bounds.py``.

    python reproduction/benchmarks/probes/car_stopping.py [--steps 50000] [--seed 0] [--episodes 100]

Writes reproduction/benchmarks/results/car_stopping.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np

from gcslnf_reproduction.instruments.rollout import greedy, play_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.spec import FINAL_SEED
from sb3_gcslnf import ALGORITHMS, configure_torch_for_small_networks
from sb3_gcslnf.envs import ENVIRONMENTS

ENV_ID = "sb3_gcslnf/CarPointMass-v0"
RESULTS = Path(__file__).parents[1] / "results" / "car_stopping.md"


def rollouts(act, episodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Distance to the goal position and speed after each step, (episodes, T) each."""
    played = list(play_episodes(ENV_ID, act, episodes, FINAL_SEED))
    distances = [[step.info["position_distance"] for step in steps] for steps in played]
    return np.array(distances), np.array([[step.info["velocity_distance"] for step in steps] for steps in played])


def reported_steps(horizon: int) -> range:
    """The step indices of the table's columns: after 10, 20, ... steps."""
    return range(9, horizon, 10)


def rollout_rows(name: str, distances: np.ndarray, speeds: np.ndarray) -> list[str]:
    every = reported_steps(distances.shape[1])
    arrived_moving = np.mean((distances[:, -1] < 0.1) & (speeds[:, -1] > 0.05))
    return [f"| {name} | " + " | ".join(f"{distances[:, t].mean():.3f} / {speeds[:, t].mean():.3f}" for t in every)
            + f" | {arrived_moving:.2f} |"]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    model = ALGORITHMS["gcslnf"].make(gym.make(ENV_ID), seed=args.seed).learn(args.steps)
    buffer = model.replay_buffer
    stored = buffer.next_observations["achieved_goal"][: buffer.pos if not buffer.full else None, 0]
    stored_speed = np.linalg.norm(stored[:, 2:], axis=1)
    gcslnf = rollouts(greedy(model), args.episodes)
    scripted = rollouts(ENVIRONMENTS[ENV_ID].scripted_policy, args.episodes)
    steps = " | ".join(f"t = {t + 1}" for t in reported_steps(gcslnf[0].shape[1]))
    lines = [
        f"# Does GCSL-NF's car stop? ({Path(__file__).name})",
        "",
        f"`python reproduction/benchmarks/probes/car_stopping.py --steps {args.steps} "
        f"--seed {args.seed} --episodes {args.episodes}`; "
        f"{versions_line()}.",
        "",
        f"Stored states (hindsight goals' pool, {len(stored)}): speed < 0.02 in {np.mean(stored_speed < 0.02):.3f}, "
        f"< 0.05 in {np.mean(stored_speed < 0.05):.3f}; median speed {np.median(stored_speed):.3f}. "
        "Every desired goal has speed 0.",
        "",
        "Greedy episodes, mean distance to the goal position / speed after t steps, and the share that ends within 0.1"
        " of the goal but faster than 0.05:",
        "",
        f"| policy | {steps} | arrived, moving |",
        "|---|" + "---|" * len(reported_steps(gcslnf[0].shape[1])) + "---|",
        *rollout_rows(f"GCSL-NF, {args.steps} steps, seed {args.seed}", *gcslnf),
        *rollout_rows("PD controller", *scripted),
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    RESULTS.write_text(text)


if __name__ == "__main__":
    main()
