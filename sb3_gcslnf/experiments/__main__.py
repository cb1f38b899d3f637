"""``python -m sb3_gcslnf.experiments run|report``: the paper's Tables 3 and 4 from one command.

    python -m sb3_gcslnf.experiments run [--algos gcslnf her_dqn] [--rows point_mass obstacle] [--seeds 0 1 2]
                                         [--steps N] [--results benchmarks/results/runs] [--address RAY_ADDRESS]
    python -m sb3_gcslnf.experiments report [--results benchmarks/results/runs]

``run`` starts every (algorithm, row, seed) without a result file as a Ray task and prints each as it
finishes; run it again to resume what was stopped. ``report`` writes ``tables.md`` and ``figures/`` beside
the results folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.experiments.grid import grid, pending, run_on_ray
from sb3_gcslnf.experiments.report import report
from sb3_gcslnf.experiments.runs import RunSpec
from sb3_gcslnf.experiments.tables import ROWS

RESULTS = Path("benchmarks/results/runs")
BOUNDS = Path("benchmarks/results/envs_bounds.json")


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog="python -m sb3_gcslnf.experiments", description=__doc__.splitlines()[0])
    commands = main.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run the grid (or what of it has no result file yet)")
    run.add_argument("--algos", nargs="+", choices=list(ALGORITHMS), help="default: every algorithm of each row's table")
    run.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS))
    run.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    run.add_argument("--steps", type=int, help="env steps of every run (default: each row's budget)")
    run.add_argument("--eval-freq", type=int, default=RunSpec.eval_freq, help="env steps between points of the curve")
    run.add_argument("--eval-episodes", type=int, default=RunSpec.eval_episodes, help="greedy episodes per point")
    run.add_argument("--final-episodes", type=int, default=RunSpec.final_episodes, help="greedy episodes at the end")
    run.add_argument("--results", type=Path, default=RESULTS)
    run.add_argument("--address", help="a Ray cluster to join (default: RAY_ADDRESS, else Ray starts here)")
    show = commands.add_parser("report", help="write tables.md and the figures from the result files")
    show.add_argument("--results", type=Path, default=RESULTS)
    show.add_argument("--out", type=Path, help="default: the results folder's parent")
    show.add_argument("--bounds", type=Path, default=BOUNDS, help="random and scripted bounds (benchmarks/envs_bounds.py)")
    return main


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_args(argv)
    if args.command == "report":
        print(report(args.results, args.out or args.results.parent, args.bounds))
        return
    specs = grid(args.algos, args.rows, args.seeds, args.steps, eval_freq=args.eval_freq,
                 eval_episodes=args.eval_episodes, final_episodes=args.final_episodes)  # fmt: skip
    todo = pending(specs, args.results)
    print(f"{len(specs)} runs, {len(specs) - len(todo)} finished before, {len(todo)} to run", flush=True)
    for count, (spec, result) in enumerate(run_on_ray(todo, args.results, args.address) if todo else [], start=1):
        finals = ", ".join(f"{key} {value:.3f}" for key, value in result["final"].items())
        print(f"[{count}/{len(todo)}] {spec.name}: {finals}; {result['steps_per_second']:.0f} steps/s", flush=True)


if __name__ == "__main__":
    main()
