"""How many steps an env's scripted policy needs: its final distances at several horizons T.

    python reproduction/benchmarks/probes/scripted_horizons.py [--env sb3_gcslnf/Pusher-v0] [--horizons 50 75 100 200]
    [--episodes 100]

Uses the policies and episodes of ``envs_bounds.py``; prints a markdown table and writes it to
reproduction/benchmarks/results/scripted_horizons.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gcslnf_reproduction.instruments.rollout import run_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from sb3_gcslnf.envs import ENVIRONMENTS

RESULTS = Path(__file__).parents[1] / "results" / "scripted_horizons.md"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="sb3_gcslnf/Pusher-v0", choices=list(ENVIRONMENTS))
    parser.add_argument("--horizons", type=int, nargs="+", default=[50, 75, 100, 200])
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    entry = ENVIRONMENTS[args.env]
    rows = {horizon: run_episodes(args.env, entry.scripted_policy, args.episodes, 0, max_episode_steps=horizon)
            for horizon in args.horizons}  # fmt: skip
    metrics = [key for key in rows[args.horizons[0]] if key != "distance"]
    lines = [f"# {entry.scripted_policy_name} on {args.env} at several horizons ({Path(__file__).name})", "",
             f"{args.episodes} episodes each (the registered horizon is {entry.max_episode_steps}); {versions_line()}.", "",
             "| T | " + " | ".join(metrics) + " |", "|---|" + "---|" * len(metrics)]  # fmt: skip
    lines += [
        f"| {horizon} | " + " | ".join(f"{finals[key].mean():.3f}" for key in metrics) + " |"
        for horizon, finals in rows.items()
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    RESULTS.write_text(text)


if __name__ == "__main__":
    main()
