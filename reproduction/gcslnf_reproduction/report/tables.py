"""Tables 3 and 4 beside the paper's, and the table of a row's kinds of episode."""

from __future__ import annotations

import numpy as np

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.levels import load_levels
from gcslnf_reproduction.report.cells import METRIC_NAMES, NOT_IN_PAPER, Levels, budget, cell, learned_mark, levels_cell
from gcslnf_reproduction.report.loading import finals, stale_mark
from gcslnf_reproduction.tables import EXTRAS, ROWS, TableRow
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.envs import ENVIRONMENTS


def row_lines(row: TableRow, results: Results, stale: set[str] | None = None, levels: Levels | None = None) -> list[str]:
    """Two lines per metric of ``row``, one cell per column (the paper's, then the extra ones): ours (mean ± std
    over seeds, the number of seeds) and the paper's, whose extra cells are "—" (not in the paper); the lowest
    mean of each line in bold (ours: over the columns of the current code's configurations, every column where
    none is), a cell without runs marked missing, a cell whose configuration hash is in ``stale`` (not the current
    code's) marked †, a cell that learned nothing against the row's stay level (``levels``, default ``levels.json``)
    marked ∅; the row's stay and random levels beside its name."""
    levels = load_levels() if levels is None else levels
    lines = []
    for metric in row.metrics:
        ours = {algo: finals(results, row.name, algo, metric) for algo in row.all_algorithms}
        present = {algo: values.mean() for algo, values in ours.items() if len(values)}
        mark = {algo: stale_mark(results, row.name, algo, stale) for algo in ours}
        best_ours = min(({algo: mean for algo, mean in present.items() if not mark[algo]} or present).values(), default=None)
        best_paper = min(figure.mean for figure in row.paper[metric].values())
        cells = [(cell(v.mean(), v.std(), v.mean() == best_ours, len(v)) + learned_mark(v.mean(), row.name, metric, levels)
                  if len(v) else "missing") + mark[algo] for algo, v in ours.items()]  # fmt: skip
        paper = [cell(f.mean, f.std, f.mean == best_paper) + learned_mark(f.mean, row.name, metric, levels)
                 for f in row.paper[metric].values()]  # fmt: skip
        paper += [NOT_IN_PAPER] * len(row.extra_algorithms)
        label = f"{row.name} ({budget(row, results)})"
        lines.append(f"| {label} | {METRIC_NAMES[metric]} | {levels_cell(row.name, metric, levels)} | ours | "
                     + " | ".join(cells) + " |")  # fmt: skip
        lines.append("| | | | paper | " + " | ".join(paper) + " |")
    return lines


def rows_of(columns: tuple[str, ...]) -> list[TableRow]:
    """The rows whose paper columns are ``columns`` (``TABLE_3`` or ``TABLE_4``)."""
    return [row for row in ROWS.values() if row.algorithms == columns]


def table(
    columns: tuple[str, ...], results: Results, title: str, stale: set[str] | None = None, levels: Levels | None = None
) -> str:
    """The table of the rows whose paper columns are ``columns``, with the extra columns (``EXTRAS``) after them."""
    names = [ALGORITHMS[algo].paper_name for algo in (*columns, *EXTRAS[columns])]
    lines = [f"### {title}", "", "| row | metric | stay / random | | " + " | ".join(names) + " |",
             "|---|---|---|---|" + "---|" * len(names)]  # fmt: skip
    for row in rows_of(columns):
        lines += row_lines(row, results, stale, levels)
    return "\n".join(lines)


def kinds_table(row: TableRow, results: Results, stale: set[str] | None = None) -> str:
    """For a row whose env sorts its episodes into kinds (``EnvEntry.episode_kinds``: the obstacle's routes), each
    column's final distance on each kind apart (mean ± std over seeds; † where its configuration is not the current
    code's, as in ``row_lines``), and each kind's share of the final episodes (the same reset seeds for every
    column); "" for another row or without runs that record the kinds."""
    entry = ENVIRONMENTS[row.env_id]
    if not entry.episode_kinds:
        return ""
    share = f"{entry.episode_kinds[0]}/share"
    recorded = {algo: runs for algo in row.all_algorithms
                if (runs := results.get((row.name, algo))) and all(share in run["final"] for run in runs)}  # fmt: skip
    if not recorded:
        return ""
    first = next(iter(recorded.values()))[0]["final"]
    names = [f"{kind} ({first[f'{kind}/share']:.0%})" for kind in entry.episode_kinds]
    lines = [f"### {row.name}: the final distance by kind of episode", "",
             f"The final episodes split by `info[{entry.episode_kind_key!r}]` (the env's docstring says what each kind "
             "is), with each kind's share of them.", "",
             "| column | all | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]  # fmt: skip
    for algo, runs in recorded.items():
        cells = []
        for metric in ("distance", *(f"{kind}/distance" for kind in entry.episode_kinds)):
            values = np.array([value for run in runs if not np.isnan(value := run["final"].get(metric, np.nan))])
            cells.append(cell(values.mean(), values.std(), False, len(values)) if len(values) else "—")
        lines.append(
            f"| {ALGORITHMS[algo].paper_name}{stale_mark(results, row.name, algo, stale)} | " + " | ".join(cells) + " |"
        )
    return "\n".join(lines)
