"""GCSL-NF against SB3 DQN + HerReplayBuffer (the paper's HER DQN) on point mass.

Both train for the same env-step budget at one gradient step per env step and are
evaluated on 100 greedy episodes; prints and writes mean +- std over seeds of the
final distance to the goal and of env steps per second (wall time of ``learn``).

    python benchmarks/point_mass_gcslnf_vs_her_dqn.py [--steps 30000] [--seeds 0 1 2] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from multiprocessing import get_context
from pathlib import Path

import gymnasium as gym
import numpy as np

RESULTS = Path(__file__).parent / "results"
ENV_ID = "sb3_gcslnf/PointMass-v0"
PAPER = {"GCSLNF": 0.085, "HER DQN": 0.066}  # Table 3, final distance, 5 seeds


def run(job: tuple[str, int, int]) -> dict:
    algorithm, seed, steps = job
    import sb3_gcslnf
    from sb3_gcslnf import GCSLNF, evaluate_final_distance
    from sb3_gcslnf.common.goal_algorithm import configure_torch_for_small_networks
    from sb3_gcslnf.her import make_her_dqn

    configure_torch_for_small_networks(1)  # the same torch settings for both
    if algorithm == "GCSLNF":
        model = GCSLNF("MultiInputPolicy", gym.make(ENV_ID), seed=seed)
    else:
        model = make_her_dqn(gym.make(ENV_ID, reward_type="l2"), seed=seed)
    start = time.perf_counter()
    model.learn(steps)
    seconds = time.perf_counter() - start
    final = evaluate_final_distance(model, gym.make(ENV_ID), n_episodes=100)
    return {
        "algorithm": algorithm,
        "seed": seed,
        "steps": steps,
        "updates": int(model._n_updates),
        "learn_seconds": seconds,
        "steps_per_second": steps / seconds,
        "final_distance": float(final["distance"].mean()),
        "success_rate": float(final["is_success"].mean()),
        "versions": {"sb3_gcslnf": sb3_gcslnf.__version__},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--workers", type=int, default=2, help="parallel runs (one torch thread each)")
    parser.add_argument("--output", type=Path, default=RESULTS / "point_mass_gcslnf_vs_her_dqn")
    args = parser.parse_args()

    jobs = [(algorithm, seed, args.steps) for seed in args.seeds for algorithm in ("GCSLNF", "HER DQN")]
    with get_context("spawn").Pool(args.workers) as pool:
        runs = pool.map(run, jobs, chunksize=1)

    import stable_baselines3
    import torch

    header = (
        f"point mass, {args.steps} env steps, 1 gradient step per env step, {len(args.seeds)} seeds "
        f"{args.seeds}, 100 greedy eval episodes, {args.workers} runs in parallel; torch {torch.__version__}, "
        f"stable-baselines3 {stable_baselines3.__version__}, python {platform.python_version()}, "
        f"{platform.processor() or platform.machine()}"
    )
    lines = [
        f"# GCSL-NF vs HER DQN ({Path(__file__).name})",
        "",
        header,
        "",
        "| algorithm | final distance (mean +- std over seeds) | paper (Table 3) | success rate | env steps/s |",
        "|---|---|---|---|---|",
    ]
    for algorithm in ("GCSLNF", "HER DQN"):
        mine = [r for r in runs if r["algorithm"] == algorithm]
        distance = np.array([r["final_distance"] for r in mine])
        speed = np.array([r["steps_per_second"] for r in mine])
        success = np.array([r["success_rate"] for r in mine])
        lines.append(
            f"| {algorithm} | {distance.mean():.3f} +- {distance.std():.3f} | {PAPER[algorithm]:.3f} | "
            f"{success.mean():.2f} | {speed.mean():.0f} +- {speed.std():.0f} |"
        )
    report = "\n".join(lines) + "\n"
    print(report)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.with_suffix(".md").write_text(report)
    args.output.with_suffix(".json").write_text(json.dumps({"header": header, "runs": runs}, indent=2))


if __name__ == "__main__":
    main()
