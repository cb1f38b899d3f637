"""``python -m gcslnf_reproduction run|report|migrate``: the paper's Tables 3 and 4 from one command.

    python -m gcslnf_reproduction run [--algos gcslnf her_dqn] [--rows point_mass obstacle] [--seeds 0 1 2]
                                         [--steps N] [--results reproduction/grid/results] [--address RAY_ADDRESS]
    python -m gcslnf_reproduction report [--results reproduction/grid/results]
    python -m gcslnf_reproduction migrate [--results reproduction/grid/results]

``run`` starts every (algorithm, row, seed) without a finished result of its current configuration as a Ray
task and prints each as it finishes (with its warnings), and the runs that failed; run it again to resume what
was stopped. ``report`` writes ``tables.md`` and ``figures/`` beside the results folder. ``migrate`` brings result
files of an older format to the current one, in place. ``report`` and ``migrate`` refuse (exit status 2) a folder,
given or the default (relative to the current folder), that holds no result file of the grid's format.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gcslnf_reproduction.files import DamagedResult, load_result
from gcslnf_reproduction.spec import SEED_LIMIT, RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS

RESULTS = Path("reproduction/grid/results")
PROG = "python -m gcslnf_reproduction"


def _integer(minimum: int, limit: int | None = None):
    """An argparse type: an integer >= ``minimum`` (and < ``limit``: numpy's seed range), or an error that says so."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer >= {minimum}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer >= {minimum}, got {value}")
        if limit is not None and value >= limit:
            raise argparse.ArgumentTypeError(f"must be an integer < {limit} (numpy's seed range), got {value}")
        return value

    parse.__name__ = f"integer >= {minimum}"
    return parse


def _results_folder(text: str) -> Path:
    """An argparse type for ``report``/``migrate``: a folder that exists and holds a result file of the grid's
    format (``<row>/<run>.json`` that ``load_result`` reads)."""
    folder = Path(text)
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(f"{folder} is not a folder (run the grid there first, or check the path)")
    files = sorted(folder.glob("*/*.json"))
    if not files:
        raise argparse.ArgumentTypeError(f"{folder} holds no result files (<row>/<run>.json)")
    for path in files:
        try:
            load_result(path)
            return folder
        except DamagedResult as error:
            first = error
    raise argparse.ArgumentTypeError(f"{folder} holds no result file of the grid's format: none of its {len(files)} "
                                     f"<row>/<run>.json files is one ({first})")  # fmt: skip


def _folders(main: argparse.ArgumentParser, given: list[Path] | None) -> list[Path]:
    """The results folders given, or the default checked as ``_results_folder`` checks a given one."""
    if given:
        return given
    try:
        return [_results_folder(str(RESULTS))]
    except argparse.ArgumentTypeError as error:
        main.error(f"argument --results (default {RESULTS}, under the current folder {Path.cwd()}): {error}")


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    commands = main.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run the grid (or what of it has no finished result yet)")
    run.add_argument("--algos", nargs="+", choices=list(ALGORITHMS), help="default: every algorithm of each row's table")
    run.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS))
    run.add_argument("--seeds", nargs="+", type=_integer(0, SEED_LIMIT), default=[0, 1, 2])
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
    show.add_argument("--results", type=_results_folder, help=f"default: {RESULTS}, under the current folder")
    show.add_argument("--out", type=Path, help="default: the results folder's parent")
    show.add_argument("--bounds", type=Path, help="random and scripted bounds (default: the package's envs_bounds.json)")
    migrate = commands.add_parser("migrate", help="bring result files of an older format to the current one, in place")
    migrate.add_argument("--results", nargs="+", type=_results_folder, help=f"default: {RESULTS}, under the current folder")
    return main


def run_grid(args: argparse.Namespace) -> None:
    """``run``: the runs without a finished result, on Ray; exits with status 1 naming the runs that failed."""
    import os

    from gcslnf_reproduction.grid import absent_columns, check_address, grid, pending, run_on_ray

    try:
        specs = grid(args.algos, args.rows, args.seeds, args.steps, eval_freq=args.eval_freq,
                     eval_episodes=args.eval_episodes, final_episodes=args.final_episodes)  # fmt: skip
        address = args.address or os.environ.get("RAY_ADDRESS")
        if address:
            check_address(address)  # before any work: Ray retries an address that does not answer for minutes
    except (ValueError, ConnectionError) as error:
        raise SystemExit(f"{PROG} run: {error}") from None
    for note in absent_columns(args.algos or [], args.rows):
        print(f"note: {note}", flush=True)
    try:
        todo, notes = pending(specs, args.results)
    except ValueError as error:  # a path of the results folder that resolves outside it
        raise SystemExit(f"{PROG} run: {error}") from None
    for name, status in notes.items():
        if status != "missing":
            print(f"{name}: {status}", flush=True)
    print(f"{len(specs)} runs, {len(specs) - len(todo)} finished before, {len(todo)} to run", flush=True)
    failed = []
    for count, (spec, result) in enumerate(run_on_ray(todo, args.results, args.address) if todo else [], start=1):
        if "skipped" in result or "failed" in result:
            word = "skipped" if "skipped" in result else "failed"
            print(f"[{count}/{len(todo)}] {spec.name}: {word}, {result[word]}", flush=True)
            failed += [spec.name] if word == "failed" else []
            continue
        finals = ", ".join(f"{key} {value:.3f}" for key, value in result["final"].items())
        print(f"[{count}/{len(todo)}] {spec.name}: {finals}; {result['steps_per_second']:.0f} steps/s", flush=True)
    if failed:
        raise SystemExit(f"{PROG} run: {len(failed)} run(s) failed ({', '.join(failed)}); the others are kept, "
                         "and running the command again retries these")  # fmt: skip


def main(argv: list[str] | None = None) -> None:
    commands = parser()
    args = commands.parse_args(argv)
    if args.command == "run":
        run_grid(args)
    elif args.command == "report":
        from gcslnf_reproduction.report import BOUNDS, report
        from gcslnf_reproduction.report.loading import NothingToReport

        (folder,) = _folders(commands, args.results and [args.results])
        try:
            print(report(folder, args.out or folder.parent, args.bounds or BOUNDS))
        except NothingToReport as error:
            commands.error(f"report: {error}")
    else:
        from gcslnf_reproduction.migrate import migrate_folder

        refused = 0
        for folder in _folders(commands, args.results):
            for line in migrate_folder(folder):
                print(line, flush=True)
                refused += ": not migrated, " in line
        if refused:
            print(f"{PROG} migrate: {refused} file(s) not migrated, left as they were (see above)", file=sys.stderr)
            raise SystemExit(1)


if __name__ == "__main__":
    main()
