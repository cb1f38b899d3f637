"""Measured sweeps of what the paper leaves open, on the experiment harness (resumable, one Ray task per run).

Each named variant is a set of constructor arguments of one algorithm; every (variant, row, seed) is a run
of ``gcslnf_reproduction`` (the row's budget, a curve with the training instruments every 2,500 steps,
the row's greedy final episodes: 100, the obstacle's 500), written under ``--results``. The script then prints
and writes a table of the final distance per variant and row (mean ± std over seeds), the paper's figure beside
it, to ``<results>/<algo>__<rows>__<variants>.md``. A sweep's obstacle runs of the 100-episode evaluation read
as stale: rerun, they take the 500-episode one.

    python reproduction/benchmarks/sweep.py --algo gcslnf --rows four_room obstacle --seeds 0 1 2 [--variants default batch512]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results, plot_curves
from gcslnf_reproduction.grid import pending, run_on_ray
from gcslnf_reproduction.report import METRIC_NAMES, load_results
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS, TIME_TO_TARGET
from gcslnf_reproduction.variants import VARIANTS, settings, variant_spec

RESULTS = Path(__file__).parent / "results" / "sweeps"


def specs(
    algo: str, variants: list[str], rows: list[str], seeds: list[int], steps: int | None, keep_models: bool = False
) -> list[RunSpec]:
    return [
        variant_spec(algo, row, name, seed, steps or ROWS[row].steps, keep_models)
        for row in rows
        for name in variants
        for seed in seeds
    ]


def label_of(algo: str, variant: str) -> str:
    """The run label of a variant: ``gcslnf`` for the defaults, ``gcslnf-batch512`` otherwise."""
    return algo if variant == "default" else f"{algo}-{variant}"


def table(algo: str, variants: list[str], rows: list[str], loaded: Results) -> str:
    """Final distances per variant and row; a row of several metrics (LiDAR, pusher, cars) shows each, split by /."""
    headers = [f"{row} ({' / '.join(METRIC_NAMES[metric] for metric in ROWS[row].metrics)})" for row in rows]
    lines = ["| variant | settings | " + " | ".join(headers) + " |", "|---|---|" + "---|" * len(rows)]
    for name in variants:
        label = label_of(algo, name)
        cells = []
        for row in rows:
            runs = loaded.get((row, label), [])
            values = [np.array([result["final"][metric] for result in runs]) for metric in ROWS[row].metrics]
            cells.append(
                " / ".join(f"{v.mean():.3f} ± {v.std():.3f}" for v in values) + f" ({len(runs)})" if runs else "missing"
            )
        lines.append(f"| {name} | `{settings(algo)[name] or 'defaults'}` | " + " | ".join(cells) + " |")

    def paper_cell(row: str) -> str:
        if algo not in ROWS[row].algorithms:
            return "not in the paper"
        return " / ".join(
            f"{ROWS[row].paper[m][algo].mean:.3f} ± {ROWS[row].paper[m][algo].std:.3f}" for m in ROWS[row].metrics
        )

    paper = [paper_cell(row) for row in rows]
    lines.append("| paper | | " + " | ".join(paper) + " |")
    return "\n".join(lines)


def reached(result: dict, metric: str, target: float) -> tuple[int, float] | None:
    """Env steps and training seconds at the first curve point whose ``metric`` is <= ``target`` (runs older
    than the curve's clock: the steps at the run's mean steps/s)."""
    point = next((point for point in result["curve"] if point[metric] <= target), None)
    if point is None:
        return None
    return point["steps"], point.get("learn_seconds", point["steps"] / result["steps_per_second"])


def time_to_target_table(algo: str, variants: list[str], rows: list[str], loaded: Results) -> str:
    """Mean env steps and training seconds to the row's target of ``speed.py`` (over the seeds that reach it)."""
    rows = [row for row in rows if ROWS[row].env_id in TIME_TO_TARGET]
    if not rows:
        return ""
    lines = ["| variant | " + " | ".join(f"{row} (<= {TIME_TO_TARGET[ROWS[row].env_id]})" for row in rows) + " |",
             "|---|" + "---|" * len(rows)]  # fmt: skip
    for name in variants:
        runs = {row: loaded.get((row, label_of(algo, name)), []) for row in rows}
        cells = []
        for row, row_runs in runs.items():
            times = [reached(result, ROWS[row].metrics[0], TIME_TO_TARGET[ROWS[row].env_id]) for result in row_runs]
            times = np.array([time for time in times if time is not None]).reshape(-1, 2)  # (steps, seconds) rows
            if len(times):
                steps, seconds = times.mean(axis=0)
                cells.append(f"{steps:.0f} steps, {seconds:.0f} s ({len(times)}/{len(row_runs)} reached)")
            else:
                cells.append(f"not reached (0/{len(row_runs)})")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n\nTime to target (first curve point at or below it; training seconds exclude evaluation):\n\n" + "\n".join(lines)


def windowed_curve_table(algo: str, variants: list[str], rows: list[str], loaded: Results, window: int = 10_000) -> str:
    """Where each curve flattens: the row's first metric at the curve's evaluations, mean over seeds and over
    each ``window`` env steps."""
    cells: dict[tuple[str, str], dict[int, float]] = {}
    for name in variants:
        for row in rows:
            runs = loaded.get((row, label_of(algo, name)), [])
            points = np.array([(point["steps"], point[ROWS[row].metrics[0]]) for run in runs for point in run["curve"]])
            if len(points):
                window_ends = np.ceil(points[:, 0] / window).astype(int) * window  # window (end - window, end]
                cells[name, row] = {end: points[window_ends == end, 1].mean() for end in np.unique(window_ends)}
    if not cells:
        return ""
    ends = sorted({end for means in cells.values() for end in means})
    lines = ["| variant | row | " + " | ".join(f"{end // 1000}k" for end in ends) + " |", "|---|---|" + "---|" * len(ends)]
    for (name, row), means in cells.items():
        lines.append(f"| {name} | {row} | " + " | ".join(f"{means[end]:.3f}" if end in means else "" for end in ends) + " |")
    return (f"\n\nThe curves by {window // 1000}k env steps (first metric; mean over seeds and over the evaluations of "
            f"each window, {window // 1000}k = the window ending there):\n\n" + "\n".join(lines))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="gcslnf", choices=list(VARIANTS))
    parser.add_argument("--variants", nargs="+")
    parser.add_argument("--rows", nargs="+", default=["four_room", "obstacle"], choices=list(ROWS))
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--steps", type=int, help="default: each row's budget")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--address")
    parser.add_argument("--keep-models", action="store_true", help="save each trained model beside its result file")
    args = parser.parse_args()
    variants = args.variants or list(VARIANTS[args.algo])
    results = args.results / args.algo
    todo, notes = pending(specs(args.algo, variants, args.rows, args.seeds, args.steps, args.keep_models), results)
    for name, status in notes.items():
        print(f"{name}: {status}", flush=True)
    print(f"{len(todo)} runs to go", flush=True)
    for spec, result in run_on_ray(todo, results, args.address) if todo else []:
        print(f"{spec.name}: {result.get('final', result)}", flush=True)
    loaded = load_results(results)
    text = f"# Sweep of {args.algo} ({Path(__file__).name})\n\nFinal distance of each metric of the row, " \
           f"mean ± std over seeds (number of runs).\n\n" + table(args.algo, variants, args.rows, loaded) \
        + time_to_target_table(args.algo, variants, args.rows, loaded) \
        + windowed_curve_table(args.algo, variants, args.rows, loaded) + "\n"  # fmt: skip
    stem = f"{args.algo}__{'_'.join(args.rows)}__{'_'.join(variants)}"
    labels = {label_of(args.algo, name): name for name in variants}
    for row in args.rows:
        metrics = {metric: METRIC_NAMES[metric] for metric in ROWS[row].metrics}
        if plot_curves(loaded, row, labels, metrics, args.results / f"{stem}__{row}.png"):
            text += f"\n![{row}]({stem}__{row}.png)\n"
    print(text)
    (args.results / f"{stem}.md").write_text(text)


if __name__ == "__main__":
    main()
