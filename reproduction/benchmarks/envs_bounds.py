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

    python reproduction/benchmarks/envs_bounds.py [--episodes 100] [--seed 0]

Prints a markdown table and writes it to reproduction/benchmarks/results/envs_bounds.md, and the means to
``reproduction/gcslnf_reproduction/envs_bounds.json`` (the floors and ceilings by which the experiment report normalises
each row; it ships inside the package).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.rollout import run_episodes
from gcslnf_reproduction.instruments.versions import versions, versions_line
from gcslnf_reproduction.report import BOUNDS
from sb3_gcslnf import configure_torch_for_small_networks  # importing sb3_gcslnf registers the envs
from sb3_gcslnf.envs import ENVIRONMENTS, EnvEntry
from sb3_gcslnf.envs.registry import ScriptedPolicy

RESULTS = Path(__file__).parent / "results" / "envs_bounds.md"


def format_row(entry: EnvEntry, policy_name: str, finals: dict[str, np.ndarray]) -> str:
    """One table row: mean ± std of ``distance``, then of every other distance."""

    def cell(key: str) -> str:
        return f"{finals[key].mean():.3f} ± {finals[key].std():.3f}"

    others = "; ".join(f"{key.removesuffix('_distance')} {cell(key)}" for key in finals if key != "distance")
    return f"| {entry.name} | {entry.max_episode_steps} | {policy_name} | {cell('distance')} | {others} |"


Measured = dict[str, dict[str, tuple[str, dict[str, np.ndarray]] | str]]  # env id -> "random"/"scripted" -> result


def measure(entries: Iterable[EnvEntry], episodes: int, seed: int) -> Measured:
    """Final distances of the random and (where the entry has one) the scripted policy of every entry, printing each
    table row as it is measured; an entry whose extra is missing gets the error's text instead."""
    measured: Measured = {}
    for entry in entries:
        policies: list[tuple[str, str, ScriptedPolicy | None]] = [("random", "random", None)]
        if entry.scripted_policy is not None:
            policies.append(("scripted", entry.scripted_policy_name, entry.scripted_policy))
        results: dict[str, tuple[str, dict[str, np.ndarray]] | str] = {}
        for kind, policy_name, policy in policies:
            try:
                results[kind] = (policy_name, run_episodes(entry.id, policy, episodes, seed))
            except ImportError as error:
                results[kind] = f"skipped: {error}"
                break
        measured[entry.id] = results
        for row in rows_of(entry, results):
            print(row, flush=True)
    return measured


def rows_of(entry: EnvEntry, results: dict[str, tuple[str, dict[str, np.ndarray]] | str]) -> list[str]:
    rows = []
    for kind, result in results.items():
        if isinstance(result, str):
            rows.append(f"| {entry.name} | {entry.max_episode_steps} | {kind} | {result} | |")
        else:
            rows.append(format_row(entry, *result))
    return rows


def table(entries: Iterable[EnvEntry], episodes: int, seed: int, measured: Measured | None = None) -> str:
    """The markdown table of every entry's rows (measured now unless ``measured`` is given)."""
    entries = list(entries)
    measured = measure(entries, episodes, seed) if measured is None else measured
    rows = ["| env | T | policy | distance | other distances |", "|---|---|---|---|---|"]
    for entry in entries:
        rows += rows_of(entry, measured[entry.id])
    return "\n".join(rows)


def bounds(measured: Measured) -> dict[str, dict[str, dict[str, float]]]:
    """env id -> "random" / "scripted" -> info key -> mean final value: the floors and ceilings the experiment
    report normalises by."""
    return {
        env_id: {kind: {key: float(values.mean()) for key, values in result[1].items()}
                 for kind, result in results.items() if not isinstance(result, str)}
        for env_id, results in measured.items()
    }  # fmt: skip


def header(episodes: int, seed: int, seconds: float) -> str:
    """The results file's title and the protocol, versions and timing it was made with."""
    return (
        "# Environment bounds: final distance to the goal\n\n"
        f"Mean ± std over {episodes} episodes (reset seeds {seed}..{seed + episodes - 1}, "
        f"random actions from `action_space.seed({seed})`), measured at the last step of the horizon T.\n"
        "`distance` is the goal-space L2 distance (LiDAR: between scans); the other columns are the physical "
        "distances of the paper's tables (LiDAR position in units of the map's side, orientation in radians).\n\n"
        f"Versions: {versions_line()}.\n"
        f"Generated by `python reproduction/benchmarks/envs_bounds.py --episodes {episodes} --seed {seed}` "
        f"in {seconds:.0f} s.\n\n"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--bounds", type=Path, default=BOUNDS, help="the means, for the report (shipped in the package)")
    args = parser.parse_args()
    configure_torch_for_small_networks(1)  # benchmarks run on one torch thread

    started = time.time()
    measured = measure(ENVIRONMENTS.values(), args.episodes, args.seed)
    rows = table(ENVIRONMENTS.values(), args.episodes, args.seed, measured)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(header(args.episodes, args.seed, time.time() - started) + rows + "\n")
    protocol = {"episodes": args.episodes, "seed": args.seed, "versions": versions()}
    args.bounds.write_text(json.dumps({**protocol, "bounds": bounds(measured)}, indent=2) + "\n")
    print(f"\nwrote {args.out} and {args.bounds}")


if __name__ == "__main__":
    main()
