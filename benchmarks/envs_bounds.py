"""Final distances of a random and of a simple scripted policy on every environment.

They bracket what a learner should reach: a learned policy should beat the
random one and (where the scripted one is near-optimal) come close to it.
The envs, their horizons and their scripted policies come from each env's
registry entry (``sb3_gcslnf.envs.ENVIRONMENTS``): straight line to the goal
for the point masses (blind to walls and the disc, so it stalls at them),
straight line using the true pose for LiDAR, push-then-return for pushing, a
PD controller for the cars and proportional control for Fetch (Push: get
behind the block, then push). An env without a scripted policy gets the
random row only.

    python benchmarks/envs_bounds.py [--episodes 100] [--seed 0]

Prints a markdown table and writes it to benchmarks/results/envs_bounds.md.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import platform
import sys
import time
from collections.abc import Iterable, Iterator
from pathlib import Path

import gymnasium as gym
import numpy as np

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import ENVIRONMENTS, EnvEntry
from sb3_gcslnf.envs.registry import ScriptedPolicy

if "torch" in sys.modules:
    sys.modules["torch"].set_num_threads(1)

RESULTS = Path(__file__).parent / "results" / "envs_bounds.md"


def run_episodes(env_id: str, policy: ScriptedPolicy | None, episodes: int, seed: int) -> dict[str, np.ndarray]:
    """Final-step distances (``distance`` and every ``*_distance`` info key) of each episode."""
    env = gym.make(env_id)
    env.action_space.seed(seed)
    finals: dict[str, list[float]] = {}
    for episode in range(episodes):
        obs, info = env.reset(seed=seed + episode)
        done = False
        while not done:
            action = env.action_space.sample() if policy is None else policy(env.unwrapped, obs)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        for key, value in info.items():
            if key == "distance" or key.endswith("_distance"):
                finals.setdefault(key, []).append(value)
    env.close()
    return {key: np.array(values) for key, values in finals.items()}


def format_row(entry: EnvEntry, policy_name: str, finals: dict[str, np.ndarray]) -> str:
    """One table row: mean ± std of ``distance``, then of every other distance."""

    def cell(key: str) -> str:
        return f"{finals[key].mean():.3f} ± {finals[key].std():.3f}"

    others = "; ".join(f"{key.removesuffix('_distance')} {cell(key)}" for key in finals if key != "distance")
    return f"| {entry.name} | {entry.max_episode_steps} | {policy_name} | {cell('distance')} | {others} |"


def env_rows(entry: EnvEntry, episodes: int, seed: int) -> Iterator[str]:
    """The random row and, where the entry has a scripted policy, its row; one skip row if the env's extra is missing."""
    policies: list[tuple[str, ScriptedPolicy | None]] = [("random", None)]
    if entry.scripted_policy is not None:
        policies.append((entry.scripted_policy_name, entry.scripted_policy))
    for policy_name, policy in policies:
        try:
            finals = run_episodes(entry.id, policy, episodes, seed)
        except ImportError as error:
            yield f"| {entry.name} | {entry.max_episode_steps} | {policy_name} | skipped: {error} | |"
            return
        yield format_row(entry, policy_name, finals)


def table(entries: Iterable[EnvEntry], episodes: int, seed: int) -> str:
    """The markdown table of every entry's rows, printing each row as it is measured."""
    rows = ["| env | T | policy | distance | other distances |", "|---|---|---|---|---|"]
    for entry in entries:
        for row in env_rows(entry, episodes, seed):
            rows.append(row)
            print(row, flush=True)
    return "\n".join(rows)


def versions() -> str:
    names = ["gymnasium", "stable-baselines3", "numpy", "gymnasium-robotics", "mujoco", "sb3-gcslnf"]
    found = []
    for name in names:
        try:
            found.append(f"{name} {importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"python {platform.python_version()}, " + ", ".join(found)


def header(episodes: int, seed: int, seconds: float) -> str:
    """The results file's title and the protocol, versions and timing it was made with."""
    return (
        "# Environment bounds: final distance to the goal\n\n"
        f"Mean ± std over {episodes} episodes (reset seeds {seed}..{seed + episodes - 1}, "
        f"random actions from `action_space.seed({seed})`), measured at the last step of the horizon T.\n"
        "`distance` is the goal-space L2 distance (LiDAR: between scans); the other columns are the physical "
        "distances of the paper's tables (LiDAR position in map units / 100, orientation in radians).\n\n"
        f"Versions: {versions()}.\n"
        f"Generated by `python benchmarks/envs_bounds.py --episodes {episodes} --seed {seed}` "
        f"in {seconds:.0f} s.\n\n"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()

    started = time.time()
    rows = table(ENVIRONMENTS.values(), args.episodes, args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(header(args.episodes, args.seed, time.time() - started) + rows + "\n")
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
