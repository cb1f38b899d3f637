"""Every discrete algorithm of the paper on point mass, side by side with the paper's Table 3 row.

Each algorithm trains for the same env-step budget at one gradient step per env step,
with its paper defaults, and is evaluated on 100 greedy episodes; the script prints and
writes mean +- std over seeds of the final distance to the goal, the success rate and
env steps per second (wall time of ``learn``; runs go in parallel, one core and one
torch thread each).

    python benchmarks/point_mass.py [--steps 30000] [--seeds 0 1 2] [--workers 2] [--algorithms gcslnf her_dqn ...]

The algorithms are the point-mass row of ``sb3_gcslnf.experiments.tables.ROWS`` (the registry names of
``sb3_gcslnf.ALGORITHMS``), with the paper's figures from the same place.
"""

from __future__ import annotations

import argparse
import json
import time
from multiprocessing import get_context
from pathlib import Path

import gymnasium as gym
import numpy as np

from sb3_gcslnf import ALGORITHMS, configure_torch_for_small_networks, evaluate_final_distance
from sb3_gcslnf.common.versions import versions, versions_line
from sb3_gcslnf.experiments.tables import ROWS

RESULTS = Path(__file__).parent / "results"
ROW = ROWS["point_mass"]


def run(job: tuple[str, int, int]) -> dict:
    algorithm, seed, steps = job
    configure_torch_for_small_networks(1)  # the same torch settings for SB3's DQN as for ours
    entry = ALGORITHMS[algorithm]
    model = entry.make(gym.make(ROW.env_id, **entry.env_kwargs), seed=seed)
    start = time.perf_counter()
    model.learn(steps)
    seconds = time.perf_counter() - start
    final = evaluate_final_distance(model, gym.make(ROW.env_id), n_episodes=100)
    return {
        "algorithm": algorithm,
        "seed": seed,
        "steps": steps,
        "updates": int(model._n_updates),
        "learn_seconds": seconds,
        "steps_per_second": steps / seconds,
        "final_distance": float(final["distance"].mean()),
        "success_rate": float(final["is_success"].mean()),
    }


def report(runs: list[dict], args: argparse.Namespace) -> str:
    lines = [
        f"# Point mass, all discrete algorithms ({Path(__file__).name})",
        "",
        f"{args.steps} env steps, 1 gradient step per env step, seeds {args.seeds}, 100 greedy eval episodes, "
        f"{args.workers} runs in parallel; {versions_line()}",
        "",
        "| algorithm | final distance (mean +- std over seeds) | paper Table 3 (5 seeds) | success rate | env steps/s |",
        "|---|---|---|---|---|",
    ]
    for algorithm in args.algorithms:
        mine = [r for r in runs if r["algorithm"] == algorithm]
        distance, speed, success = (
            np.array([r[key] for r in mine]) for key in ("final_distance", "steps_per_second", "success_rate")
        )
        paper = ROW.paper["distance"][algorithm]
        lines.append(
            f"| {ALGORITHMS[algorithm].paper_name} | {distance.mean():.3f} +- {distance.std():.3f} | "
            f"{paper.mean:.3f} +- {paper.std:.3f} | {success.mean():.2f} | {speed.mean():.0f} +- {speed.std():.0f} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--workers", type=int, default=2, help="parallel runs (one torch thread each)")
    parser.add_argument("--algorithms", nargs="+", default=list(ROW.algorithms), choices=list(ROW.algorithms))
    parser.add_argument("--output", type=Path, default=RESULTS / "point_mass")
    args = parser.parse_args()

    jobs = [(algorithm, seed, args.steps) for seed in args.seeds for algorithm in args.algorithms]
    runs = []
    with get_context("spawn").Pool(args.workers) as pool:
        for result in pool.imap_unordered(run, jobs):
            runs.append(result)
            print(
                f"[{len(runs)}/{len(jobs)}] {result['algorithm']} seed {result['seed']}: final distance "
                f"{result['final_distance']:.3f}, {result['steps_per_second']:.0f} steps/s",
                flush=True,
            )
    runs.sort(key=lambda r: (args.algorithms.index(r["algorithm"]), r["seed"]))
    text = report(runs, args)
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.with_suffix(".md").write_text(text)
    args.output.with_suffix(".json").write_text(json.dumps({"versions": versions(), "runs": runs}, indent=2))


if __name__ == "__main__":
    main()
