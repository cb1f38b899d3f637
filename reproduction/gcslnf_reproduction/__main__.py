"""``python -m gcslnf_reproduction run|report|migrate``: the paper's Tables 3 and 4 from one command.

    python -m gcslnf_reproduction run [--algos gcslnf her_dqn] [--rows point_mass obstacle] [--seeds 0 1 2]
                                         [--steps N] [--results reproduction/grid/results] [--address RAY_ADDRESS]
    python -m gcslnf_reproduction report [--results reproduction/grid/results]
    python -m gcslnf_reproduction migrate [--results reproduction/grid/results]

``run`` starts every (algorithm, row, seed) without a finished result of its current configuration as a Ray
task and prints each as it finishes; run it again to resume what was stopped. ``report`` writes ``tables.md``
and ``figures/`` beside the results folder. ``migrate`` brings result files of an older format to the current
one, in place.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS

RESULTS = Path("reproduction/grid/results")


def _integer(minimum: int):
    """An argparse type: an integer >= ``minimum``, or an error that says so."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer >= {minimum}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer >= {minimum}, got {value}")
        return value

    parse.__name__ = f"integer >= {minimum}"
    return parse


def _results_folder(text: str) -> Path:
    """An argparse type for ``report``/``migrate``: a folder that exists and holds result files."""
    folder = Path(text)
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(f"{folder} is not a folder (run the grid there first, or check the path)")
    if not any(folder.glob("*/*.json")):
        raise argparse.ArgumentTypeError(f"{folder} holds no result files (<row>/<run>.json)")
    return folder


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog="python -m gcslnf_reproduction", description=__doc__.splitlines()[0])
    commands = main.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run the grid (or what of it has no finished result yet)")
    run.add_argument("--algos", nargs="+", choices=list(ALGORITHMS), help="default: every algorithm of each row's table")
    run.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS))
    run.add_argument("--seeds", nargs="+", type=_integer(0), default=[0, 1, 2])
    run.add_argument("--steps", type=_integer(1), help="env steps of every run (default: each row's budget)")
    run.add_argument("--eval-freq", type=_integer(1), default=RunSpec.eval_freq, help="env steps between points of the curve")
    run.add_argument("--eval-episodes", type=_integer(1), default=RunSpec.eval_episodes, help="greedy episodes per point")
    run.add_argument(
        "--final-episodes",
        type=_integer(1),
        help="greedy episodes at the end (default: the row's, "
        + ", ".join(f"{name} {row.final_episodes}" for name, row in ROWS.items())
        + ")",
    )
    run.add_argument("--results", type=Path, default=RESULTS)
    run.add_argument("--address", help="a Ray cluster to join (default: RAY_ADDRESS, else Ray starts here)")
    show = commands.add_parser("report", help="write tables.md and the figures from the result files")
    show.add_argument("--results", type=_results_folder, default=RESULTS)
    show.add_argument("--out", type=Path, help="default: the results folder's parent")
    show.add_argument("--bounds", type=Path, help="random and scripted bounds (default: the package's envs_bounds.json)")
    migrate = commands.add_parser("migrate", help="bring result files of an older format to the current one, in place")
    migrate.add_argument("--results", nargs="+", type=_results_folder, default=[RESULTS])
    return main


def run_grid(args: argparse.Namespace) -> None:
    from gcslnf_reproduction.grid import absent_columns, grid, pending, run_on_ray

    try:
        specs = grid(args.algos, args.rows, args.seeds, args.steps, eval_freq=args.eval_freq,
                     eval_episodes=args.eval_episodes, final_episodes=args.final_episodes)  # fmt: skip
    except ValueError as error:
        raise SystemExit(f"python -m gcslnf_reproduction run: {error}") from None
    for note in absent_columns(args.algos or [], args.rows):
        print(f"note: {note}", flush=True)
    todo, notes = pending(specs, args.results)
    for name, status in notes.items():
        if status != "missing":
            print(f"{name}: {status}", flush=True)
    print(f"{len(specs)} runs, {len(specs) - len(todo)} finished before, {len(todo)} to run", flush=True)
    for count, (spec, result) in enumerate(run_on_ray(todo, args.results, args.address) if todo else [], start=1):
        if "skipped" in result:
            print(f"[{count}/{len(todo)}] {spec.name}: skipped, {result['skipped']}", flush=True)
            continue
        finals = ", ".join(f"{key} {value:.3f}" for key, value in result["final"].items())
        print(f"[{count}/{len(todo)}] {spec.name}: {finals}; {result['steps_per_second']:.0f} steps/s", flush=True)


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_args(argv)
    if args.command == "run":
        run_grid(args)
    elif args.command == "report":
        from gcslnf_reproduction.report import BOUNDS, report

        print(report(args.results, args.out or args.results.parent, args.bounds or BOUNDS))
    else:
        from gcslnf_reproduction.migrate import migrate_folder

        for folder in args.results:
            for line in migrate_folder(folder):
                print(line, flush=True)


if __name__ == "__main__":
    main()
