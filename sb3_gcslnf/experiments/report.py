"""The report of the grid: Tables 3 and 4 beside the paper's (the paper's columns, then the extra ones, which
the paper has no figure for), an aggregate over rows (rliable's interquartile mean with 95% stratified bootstrap
intervals, each row normalised by its random and scripted bounds), and one learning-curve figure per row."""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.experiments.curves import Results, plot_curves
from sb3_gcslnf.experiments.tables import EXTRAS, ROWS, TABLE_3, TABLE_4, TableRow

METRIC_NAMES = {"distance": "final distance", "orientation_distance": "orientation", "position_distance": "position",
                "puck_distance": "puck", "ee_distance": "end-effector", "velocity_distance": "velocity"}  # fmt: skip
NOT_IN_PAPER = "—"  # the paper's cell of an extra column


def load_results(results: Path) -> Results:
    """Every result file under ``results`` (checkpoints aside), grouped by row and algorithm (with its variant:
    ``gcslnf-batch512``; the paper's tables read the defaults only), sorted by seed."""
    grouped: Results = defaultdict(list)
    for path in sorted(results.glob("*/*.json")):
        result = json.loads(path.read_text())
        configuration = result["configuration"]
        variant = configuration.get("variant", "")
        label = f"{configuration['algo']}-{variant}" if variant else configuration["algo"]
        grouped[configuration["row"], label].append(result)
    for runs in grouped.values():
        runs.sort(key=lambda result: result["configuration"]["seed"])
    return dict(grouped)


def finals(results: Results, row: str, algo: str, metric: str) -> np.ndarray:
    """The final value of ``metric`` of each seed of (row, algo)."""
    return np.array([result["final"][metric] for result in results.get((row, algo), [])])


def _cell(mean: float, std: float, bold: bool, seeds: int | None = None) -> str:
    text = f"{mean:.3f} ± {std:.3f}"
    text = f"**{text}**" if bold else text
    return text if seeds is None else f"{text} ({seeds})"


def _setting(results: Results, key: str, rows: list[str] | None = None) -> str:
    """The value of configuration ``key`` shared by the runs (of ``rows``), or the values found."""
    values = sorted({run["configuration"][key] for (row, _), runs in results.items() if rows is None or row in rows
                     for run in runs})  # fmt: skip
    return " / ".join(map(str, values)) or "none"


def _budget(row: TableRow, results: Results) -> str:
    """The env steps of the row's runs (its budget when it has none yet)."""
    steps = _setting(results, "steps", [row.name])
    return f"{row.steps} steps, no runs" if steps == "none" else f"{steps} steps"


def row_lines(row: TableRow, results: Results) -> list[str]:
    """Two lines per metric of ``row``, one cell per column (the paper's, then the extra ones): ours (mean ± std
    over seeds, the number of seeds) and the paper's, whose extra cells are "—" (not in the paper); the lowest
    mean of each line in bold (ours: over every column), a cell without runs marked missing."""
    lines = []
    for metric in row.metrics:
        ours = {algo: finals(results, row.name, algo, metric) for algo in row.all_algorithms}
        present = {algo: values.mean() for algo, values in ours.items() if len(values)}
        best_ours = min(present.values()) if present else None
        best_paper = min(figure.mean for figure in row.paper[metric].values())
        cells = [_cell(v.mean(), v.std(), v.mean() == best_ours, len(v)) if len(v) else "missing" for v in ours.values()]
        paper = [_cell(f.mean, f.std, f.mean == best_paper) for f in row.paper[metric].values()]
        paper += [NOT_IN_PAPER] * len(row.extra_algorithms)
        label = f"{row.name} ({_budget(row, results)})"
        lines.append(f"| {label} | {METRIC_NAMES[metric]} | ours | " + " | ".join(cells) + " |")
        lines.append("| | | paper | " + " | ".join(paper) + " |")
    return lines


def rows_of(columns: tuple[str, ...]) -> list[TableRow]:
    """The rows whose paper columns are ``columns`` (``TABLE_3`` or ``TABLE_4``)."""
    return [row for row in ROWS.values() if row.algorithms == columns]


def table(columns: tuple[str, ...], results: Results, title: str) -> str:
    """The table of the rows whose paper columns are ``columns``, with the extra columns (``EXTRAS``) after them."""
    names = [ALGORITHMS[algo].paper_name for algo in (*columns, *EXTRAS[columns])]
    lines = [f"### {title}", "", "| row | metric | | " + " | ".join(names) + " |", "|---|---|---|" + "---|" * len(names)]
    for row in rows_of(columns):
        lines += row_lines(row, results)
    return "\n".join(lines)


def _has_runs(results: Results, algo: str, tasks: list[tuple[TableRow, str]]) -> bool:
    """Whether ``algo`` has runs on every (row, metric) task."""
    return all(len(finals(results, row.name, algo, metric)) for row, metric in tasks)


def normalised_scores(
    columns: tuple[str, ...], results: Results, bounds: dict[str, dict[str, dict[str, float]]]
) -> tuple[dict[str, np.ndarray], list[str]]:
    """algo -> (seeds, tasks) scores (random - x) / (random - scripted), 1 = the scripted policy, 0 = random.

    The tasks are the (row, metric) pairs of the rows whose paper columns are ``columns`` where every one of
    the paper's algorithms has runs; the algorithms are the paper's and those extra columns (``EXTRAS``) that
    have runs on every one of these tasks (an extra column with runs on only some is left out), so that every
    score covers the same tasks, on the first seeds that all of them have."""
    tasks = [(row, metric) for row in rows_of(columns) for metric in row.metrics
             if all(_has_runs(results, algo, [(row, metric)]) for algo in columns)]  # fmt: skip
    if not tasks:
        return {}, []
    scored = [algo for algo in (*columns, *EXTRAS[columns]) if _has_runs(results, algo, tasks)]
    seeds = min(len(finals(results, row.name, algo, metric)) for row, metric in tasks for algo in scored)
    scores = {}
    for algo in scored:
        columns_of_tasks = []
        for row, metric in tasks:
            floor, ceiling = (bounds[row.env_id][kind][metric] for kind in ("random", "scripted"))
            columns_of_tasks.append((floor - finals(results, row.name, algo, metric)[:seeds]) / (floor - ceiling))
        scores[algo] = np.stack(columns_of_tasks, axis=1)
    return scores, [f"{row.name}/{METRIC_NAMES[metric]}" for row, metric in tasks]


@contextmanager
def _numpy_global_seed(seed: int) -> Iterator[None]:
    """Seeds numpy's global random state for the block and restores it after: rliable's ``StratifiedBootstrap``
    draws its resamples with ``np.random.choice``, and its ``random_state`` argument does not reach them."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def aggregate(columns: tuple[str, ...], results: Results, bounds: dict, title: str, reps: int = 2000) -> str:
    """The interquartile mean of the normalised scores with 95% stratified bootstrap intervals (rliable), one line
    per algorithm that ``normalised_scores`` scores."""
    from rliable import library as rly
    from rliable import metrics

    scores, tasks = normalised_scores(columns, results, bounds)
    if not tasks:
        return f"### {title}\n\nNo aggregate yet: no row has runs of every algorithm of the paper's columns."
    with _numpy_global_seed(0):  # the same results give the same intervals
        means, intervals = rly.get_interval_estimates(scores, lambda x: np.array([metrics.aggregate_iqm(x)]), reps=reps)
    seeds = len(next(iter(scores.values())))
    seeds_each = f"{seeds} seed{'s' if seeds > 1 else ''} each"
    lines = [f"### {title}", "", f"IQM of the normalised score over {len(tasks)} tasks ({', '.join(tasks)}), {seeds_each}; "
             "1 = the scripted policy, 0 = random (`benchmarks/results/envs_bounds.json`).", "",
             "| algorithm | IQM | 95% CI |", "|---|---|---|"]  # fmt: skip
    for algo in scores:
        low, high = intervals[algo][:, 0]
        lines.append(f"| {ALGORITHMS[algo].paper_name} | {means[algo][0]:.3f} | [{low:.3f}, {high:.3f}] |")
    return "\n".join(lines)


def curve_figure(row: TableRow, results: Results, path: Path) -> bool:
    """The row's learning curves, one panel per metric, one line per algorithm; False without runs."""
    labels = {algo: ALGORITHMS[algo].paper_name for algo in row.all_algorithms}
    return plot_curves(results, row.name, labels, {metric: METRIC_NAMES[metric] for metric in row.metrics}, path)


def _versions(results: Results) -> str:
    """The software of the runs (python, torch, SB3, ...), each with every version that occurs."""
    found: dict[str, set[str]] = defaultdict(set)
    for runs in results.values():
        for run in runs:
            for name, version in run["versions"].items():
                found[name].add(version)
    return ", ".join(f"{name} {' / '.join(sorted(versions))}" for name, versions in found.items()) or "none"


def _resumed(results: Results) -> str:
    """Which runs were resumed from a checkpoint, and what that means for comparing them."""
    resumed = [f"{run['configuration']['row']}/{run['configuration']['algo']}/seed {run['configuration']['seed']} at "
               f"{', '.join(map(str, run['resumed_at_steps']))}"
               for runs in results.values() for run in runs if run.get("resumed_at_steps")]  # fmt: skip
    if not resumed:
        return "No run was resumed from a checkpoint."
    were = "run was" if len(resumed) == 1 else "runs were"
    return (
        f"{len(resumed)} {were} resumed from a checkpoint ({'; '.join(resumed)} steps). A resumed run starts a new "
        "episode and new random streams there, so it is another sample of its seed; an uninterrupted run repeats bit "
        "for bit."
    )


def report(results: Path, out: Path, bounds_file: Path) -> str:
    """Write ``out/tables.md`` and ``out/figures/<row>.png`` from the result files; return the tables' text."""
    loaded = load_results(results)
    bounds = json.loads(bounds_file.read_text())["bounds"]
    figures = [row.name for row in ROWS.values() if curve_figure(row, loaded, out / "figures" / f"{row.name}.png")]
    n_runs = sum(len(runs) for runs in loaded.values())
    extras = [ALGORITHMS[algo].paper_name for algo in (*EXTRAS[TABLE_3], *EXTRAS[TABLE_4])]
    sections = [
        "# The paper's Tables 3 and 4, reproduced",
        "",
        f"Generated by `python -m sb3_gcslnf.experiments report --results {results}` from {n_runs} result files. "
        "Final distance to the goal after each row's budget (the same for every algorithm of a row), "
        f"{_setting(loaded, 'final_episodes')} greedy episodes with fixed seeds, mean ± std over seeds (their number in "
        "brackets); the paper's figures are its appendix C (5 seeds, its budget unstated). Lowest mean of each line in "
        f"bold. The columns after the paper's ({', '.join(extras)}) are extra baselines with rl-zoo3's settings, not in "
        f"the paper ({NOT_IN_PAPER}). Versions: {_versions(loaded)}. {_resumed(loaded)}",
        "",
        table(TABLE_3, loaded, "Table 3: discrete actions"),
        "",
        table(TABLE_4, loaded, "Table 4: continuous actions"),
        "",
        aggregate(TABLE_3, loaded, bounds, "Aggregate over Table 3"),
        "",
        aggregate(TABLE_4, loaded, bounds, "Aggregate over Table 4"),
        "",
        "### Learning curves",
        "",
        *[f"![{name}](figures/{name}.png)" for name in figures],
    ]
    text = "\n".join(sections) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "tables.md").write_text(text)
    return text
