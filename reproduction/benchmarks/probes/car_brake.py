"""The car's brake read two ways: the random and scripted levels, and GCSL-NF under the other reading.

The paper gives the car's action as "gas usage and braking force in the x and y directions" and no more. Our
default (``brake="reverse"``) treats the brake as gas towards -x / -y, so the car stops only by cancelling its
velocity; ``brake="stop"`` makes the gas a signed acceleration and the brake a force that slows the car towards
rest without reversing it. This prints the random and PD-controller final distances of both readings (the
policies of ``envs_bounds.py``) and, with ``--train-seeds``, trains each of ``--algos`` (default GCSL-NF) with its
defaults on ``brake="stop"`` at the row's budget, evaluated as the experiment harness does (100 greedy episodes,
fixed seeds), on each of ``--rows`` (default the car point mass). Seeds already trained are not trained again.

    python reproduction/benchmarks/probes/car_brake.py [--rows car_point_mass car_four_room] [--train-seeds 0 1 2]
    [--algos gcslnf her_ddpg]

Writes reproduction/benchmarks/results/car_brake.md (every row trained so far), and one JSON per trained seed to
reproduction/benchmarks/results/car_brake/<row>/.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from gcslnf_reproduction.evaluation import evaluate
from gcslnf_reproduction.instruments.rollout import run_episodes
from gcslnf_reproduction.instruments.versions import versions, versions_line
from gcslnf_reproduction.spec import FINAL_SEED
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import ALGORITHMS, configure_torch_for_small_networks
from sb3_gcslnf.envs import ENVIRONMENTS
from sb3_gcslnf.envs.car import CarPointMassEnv

CAR_ROWS = ("car_point_mass", "car_four_room")  # the harness rows of the car env, whose env ids ROWS holds
BOX = gym.spaces.Box(-1.0, 1.0, (4,))
STOP = {"brake": "stop"}  # the other reading, trained on and evaluated on
RESULTS = Path(__file__).parents[1] / "results"


def train(env_id: str, algo: str, seed: int, steps: int) -> dict:
    """``algo`` with its defaults on the car env ``env_id`` with ``brake="stop"``; the final evaluation of the harness."""
    entry = ALGORITHMS[algo]
    model = entry.make(gym.make(env_id, **STOP, **entry.env_kwargs), seed=seed)
    started = time.perf_counter()
    model.learn(steps)
    final = evaluate(model, env_id, 100, FINAL_SEED, env_kwargs=STOP)
    return {
        "algo": algo,
        "seed": seed,
        "steps": steps,
        "final": final,
        "learn_seconds": time.perf_counter() - started,
        "versions": versions(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--rows", nargs="+", default=["car_point_mass"], choices=CAR_ROWS)
    parser.add_argument("--train-seeds", type=int, nargs="*", default=[])
    parser.add_argument(
        "--algos", nargs="+", default=["gcslnf"], choices=[name for name, entry in ALGORITHMS.items() if entry.supports(BOX)]
    )
    parser.add_argument("--steps", type=int, default=50_000)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    for row in args.rows:
        for algo in args.algos:
            for seed in args.train_seeds:
                path = RESULTS / "car_brake" / row / f"{algo}_stop__seed{seed}.json"
                if not path.exists():
                    result = train(ROWS[row].env_id, algo, seed, args.steps)
                    path.parent.mkdir(parents=True, exist_ok=True)
                    path.write_text(json.dumps(result, indent=2))
                    print(row, algo, seed, result["final"], flush=True)
    lines = [f"# The car's brake, two readings ({Path(__file__).name})", "",
             f"{args.episodes} episodes each; {versions_line()}.", "",
             "| row | brake | policy | final position | final velocity |", "|---|---|---|---|---|"]  # fmt: skip
    for row in CAR_ROWS:
        env_id, folder = ROWS[row].env_id, RESULTS / "car_brake" / row
        if row not in args.rows and not folder.exists():
            continue
        for brake in CarPointMassEnv.BRAKES:
            for name, policy in (("random", None), ("PD controller", ENVIRONMENTS[env_id].scripted_policy)):
                finals = run_episodes(env_id, policy, args.episodes, 0, brake=brake)
                lines.append(
                    f"| {row} | {brake} | {name} | {finals['position_distance'].mean():.3f} | "
                    f"{finals['velocity_distance'].mean():.3f} |"
                )
        for algo, entry in ALGORITHMS.items():
            runs = [json.loads(path.read_text()) for path in sorted(folder.glob(f"{algo}_stop__seed*.json"))]
            trained = [run for run in runs if run["steps"] == args.steps]  # the table is of one budget, --steps
            if trained:
                position, velocity = (
                    [run["final"][key] for run in trained] for key in ("position_distance", "velocity_distance")
                )
                cells = [f"{np.mean(values):.3f} ± {np.std(values):.3f}" for values in (position, velocity)]
                seeds = [run["seed"] for run in trained]
                label = f"{entry.paper_name}, {args.steps} steps, seeds {seeds} (mean ± std)"
                lines.append(f"| {row} | stop | {label} | {' | '.join(cells)} |")
    text = "\n".join(lines) + "\n"
    print(text)
    (RESULTS / "car_brake.md").write_text(text)


if __name__ == "__main__":
    main()
