"""Does an agent trained on LiDAR reach near goals? Final distances by how far the goal lies from the start.

On every LiDAR reading GCSL, W-GCSL and HER DQN end the row at the no-move level, where the paper's GCSL reaches
0.435. This probe asks whether a trained agent has learnt anything locally: it trains ``--algo`` with the grid's
settings (``build_model``, the row's budget unless ``--steps``) under a sweep variant (an env reading or the
algorithm's own setting, ``gcslnf_reproduction.variants``), then plays 100 greedy episodes
(reset seeds 10_000 + i) for each horizon k of ``--horizons``, in which the goal is the pose k random moves (no
stay) away from the start: the goal's scan replaces the reset's. Beside the agent: the stay, random and scripted
(true pose) policies on the same episodes, and for each the share of episodes that stood at the goal pose at some
step. An agent that has learnt local steering reaches near goals; one that also stops there ends below the stay
level at small k.

    python reproduction/benchmarks/probes/lidar_goal_horizon.py --algo gcsl --variant center_start --seed 0

Writes reproduction/benchmarks/results/lidar_goal_horizon/<algo>__<variant>__seed<n>.{md,json}.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.spec import CURVE_SEED, build_model
from gcslnf_reproduction.tables import ROWS
from gcslnf_reproduction.variants import variant_spec
from sb3_gcslnf import configure_torch_for_small_networks
from sb3_gcslnf.envs.lidar_nav import BACKWARD, FORWARD, STAY, TURN_LEFT, TURN_RIGHT, LidarNavEnv, lidar_straight_line

RESULTS = Path(__file__).parents[1] / "results" / "lidar_goal_horizon"
MOVES = (FORWARD, BACKWARD, TURN_RIGHT, TURN_LEFT)
Policy = Callable[[LidarNavEnv, dict[str, np.ndarray]], int]


def goal_k_moves_away(env: LidarNavEnv, k: int, rng: np.random.Generator) -> None:
    """Replace the reset's goal by the pose that ``k`` random moves from the start reach; the agent stays at the
    start."""
    start = env.position.copy(), env.heading_index
    for _ in range(k):
        env.step(int(rng.choice(MOVES)))
    env.goal_position, env.goal_heading = env.position.copy(), env.heading
    env.goal_scan = env.scan(env.goal_position, env.goal_heading)
    env.position, env.heading_index = start


def final_distances(env: LidarNavEnv, policy: Policy | None, k: int, episodes: int) -> dict[str, float]:
    """Mean final position and orientation distances of ``policy`` (None: uniform random actions) over
    ``episodes`` episodes with goals ``k`` random moves away (the same goals for every policy: seeds fixed per
    episode), and the share of episodes that stood at the goal pose at some step (``reached``)."""
    finals: dict[str, list[float]] = {"position_distance": [], "orientation_distance": [], "reached": []}
    for episode in range(episodes):
        env.reset(seed=CURVE_SEED + episode)
        goal_k_moves_away(env, k, np.random.default_rng(episode))
        observation = env._observation()
        actions = np.random.default_rng(CURVE_SEED + episode)
        reached = False
        for _ in range(50):
            observation = env.step(policy(env, observation) if policy is not None else int(actions.integers(5)))[0]
            reached = reached or all(value < 1e-6 for value in env._extra_distances().values())
        for key, value in {**env._extra_distances(), "reached": float(reached)}.items():
            finals[key].append(value)
    return {key: float(np.mean(values)) for key, values in finals.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="gcsl")
    parser.add_argument("--variant", default="default", help="a variant of the algorithm's sweep, or an env reading")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, help="env steps of training (default: the row's budget)")
    parser.add_argument("--horizons", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    spec = variant_spec(args.algo, "lidar", args.variant, args.seed, args.steps or ROWS["lidar"].steps)
    model = build_model(spec)
    started = time.perf_counter()
    model.learn(spec.steps)
    seconds = time.perf_counter() - started

    def agent(env: LidarNavEnv, observation: dict[str, np.ndarray]) -> int:
        return int(model.predict(observation, deterministic=True)[0])

    policies: dict[str, Policy | None] = {"stay": lambda env, obs: STAY, "random": None,
                                          "scripted": lidar_straight_line, args.algo: agent}  # fmt: skip
    env = LidarNavEnv(**dict(spec.env_overrides))
    table = {k: {name: final_distances(env, policy, k, args.episodes) for name, policy in policies.items()}
             for k in args.horizons}  # fmt: skip
    names = list(policies)
    lines = [f"# {args.algo} on LiDAR ({args.variant}), seed {args.seed}: final distances by goal horizon", "",
             f"`python reproduction/benchmarks/probes/lidar_goal_horizon.py --algo "
             f"{args.algo} --variant {args.variant} --seed "
             f"{args.seed}`: {spec.steps} env steps of training ({seconds / 60:.0f} min), {args.episodes} greedy "
             f"episodes per horizon k (goal k random moves from the start). Final position / orientation "
             f"distance, and (in brackets) the share of episodes at the goal pose at some step.", "",
             versions_line(), "",
             "| k | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]  # fmt: skip
    for k, row in table.items():
        cells = [f"{row[name]['position_distance']:.3f} / {row[name]['orientation_distance']:.3f} "
                 f"({row[name]['reached']:.2f})" for name in names]  # fmt: skip
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    RESULTS.mkdir(parents=True, exist_ok=True)
    stem = RESULTS / f"{args.algo}__{args.variant}__seed{args.seed}"
    stem.with_suffix(".md").write_text(text)
    stem.with_suffix(".json").write_text(json.dumps({"args": vars(args), "seconds": seconds, "table": table}, indent=1))
    print(text)


if __name__ == "__main__":
    main()
