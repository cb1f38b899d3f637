"""The aggregate over a table's rows: rliable's interquartile mean of scores normalised by each row's random and
scripted levels, with 95% stratified bootstrap intervals."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.report.cells import METRIC_NAMES
from gcslnf_reproduction.report.loading import finals, stale_mark
from gcslnf_reproduction.report.tables import rows_of
from gcslnf_reproduction.tables import EXTRAS, TableRow
from sb3_gcslnf.algorithms import ALGORITHMS


def _has_runs(results: Results, algo: str, tasks: list[tuple[TableRow, str]], stale: set[str] | None) -> bool:
    """Whether ``algo`` has runs of the current code's configuration (not in ``stale``) on every (row, metric)
    task."""
    return all(len(finals(results, row.name, algo, metric)) and not stale_mark(results, row.name, algo, stale)
               for row, metric in tasks)  # fmt: skip


def normalised_scores(
    columns: tuple[str, ...], results: Results, bounds: dict[str, dict[str, dict[str, float]]], stale: set[str] | None = None
) -> tuple[dict[str, np.ndarray], list[str]]:
    """algo -> (seeds, tasks) scores (random - x) / (random - scripted), 1 = the scripted policy, 0 = random.

    The tasks are the (row, metric) pairs of the rows whose paper columns are ``columns`` where every one of
    the paper's algorithms has runs; the algorithms are the paper's and those extra columns (``EXTRAS``) that
    have runs on every one of these tasks (an extra column with runs on only some is left out), so that every
    score covers the same tasks, on the first seeds that all of them have. Runs count only where their
    configuration is the current code's (not in ``stale``): a cell kept from a former env reading is of another
    env than the bounds'."""
    tasks = [(row, metric) for row in rows_of(columns) for metric in row.metrics
             if all(_has_runs(results, algo, [(row, metric)], stale) for algo in columns)]  # fmt: skip
    if not tasks:
        return {}, []
    scored = [algo for algo in (*columns, *EXTRAS[columns]) if _has_runs(results, algo, tasks, stale)]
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


def aggregate(
    columns: tuple[str, ...], results: Results, bounds: dict, title: str, stale: set[str] | None = None, reps: int = 2000
) -> str:
    """The interquartile mean of the normalised scores with 95% stratified bootstrap intervals (rliable), one line
    per algorithm that ``normalised_scores`` scores."""
    from rliable import library as rly
    from rliable import metrics

    scores, tasks = normalised_scores(columns, results, bounds, stale)
    if not tasks:
        return f"### {title}\n\nNo aggregate yet: no row has runs of every algorithm of the paper's columns."
    with _numpy_global_seed(0):  # the same results give the same intervals
        means, intervals = rly.get_interval_estimates(scores, lambda x: np.array([metrics.aggregate_iqm(x)]), reps=reps)
    seeds = len(next(iter(scores.values())))
    seeds_each = f"{seeds} seed{'s' if seeds > 1 else ''} each"
    lines = [f"### {title}", "", f"IQM of the normalised score over {len(tasks)} tasks ({', '.join(tasks)}), {seeds_each}; "
             "1 = the scripted policy, 0 = random (`reproduction/gcslnf_reproduction/envs_bounds.json`, from "
             "`reproduction/benchmarks/envs_bounds.py`).", "",
             "| algorithm | IQM | 95% CI |", "|---|---|---|"]  # fmt: skip
    for algo in scores:
        low, high = intervals[algo][:, 0]
        lines.append(f"| {ALGORITHMS[algo].paper_name} | {means[algo][0]:.3f} | [{low:.3f}, {high:.3f}] |")
    return "\n".join(lines)
