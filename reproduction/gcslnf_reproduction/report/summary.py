"""The one-table summary the README shows: GCSL-NF here and in the paper, and the best column here."""

from __future__ import annotations

from pathlib import Path

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.levels import load_levels
from gcslnf_reproduction.report.cells import (
    METRIC_NAMES,
    NOT_LEARNED_LEGEND,
    Levels,
    cell,
    learned_mark,
    levels_cell,
    settings_text,
    versions_text,
)
from gcslnf_reproduction.report.loading import finals, stale_mark
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS


def summary(results: Results, source: Path, stale: set[str] | None = None, levels: Levels | None = None) -> str:
    """One line per row and metric: GCSL-NF here (mean ± std, seeds), the paper's GCSL-NF, and the best column
    here (the paper's and the extra ones; of the current code's configurations where one is), with a line saying
    where it comes from; what the README shows. A cell whose configuration hash is in ``stale`` (not the current
    code's) is marked †, as in the tables, one that learned nothing against the row's stay level ∅; the row's stay
    and random levels last."""
    levels = load_levels() if levels is None else levels
    lines = ["| row | metric | GCSL-NF here | GCSL-NF, paper | best column here | stay / random |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for row in ROWS.values():
        for metric in row.metrics:
            ours = {algo: finals(results, row.name, algo, metric) for algo in row.all_algorithms}
            present = {algo: values for algo, values in ours.items() if len(values)}
            mark = {algo: stale_mark(results, row.name, algo, stale) for algo in present}
            mine = ours["gcslnf"]
            learned = {algo: learned_mark(values.mean(), row.name, metric, levels) for algo, values in present.items()}
            here = (
                cell(mine.mean(), mine.std(), False, len(mine)) + learned["gcslnf"] + mark["gcslnf"]
                if len(mine)
                else "missing"
            )
            candidates = {algo: values for algo, values in present.items() if not mark[algo]} or present
            best = min(candidates, key=lambda algo: candidates[algo].mean()) if present else None
            best_cell = (
                f"{ALGORITHMS[best].paper_name} {present[best].mean():.3f}{learned[best]}{mark[best]}" if best else "missing"
            )
            paper = row.paper[metric]["gcslnf"]
            paper_cell = f"{paper.mean:.3f} ± {paper.std:.3f}{learned_mark(paper.mean, row.name, metric, levels)}"
            lines.append(f"| {row.name} | {METRIC_NAMES[metric]} | {here} | {paper_cell} | {best_cell} | "
                         f"{levels_cell(row.name, metric, levels)} |")  # fmt: skip
    note = (f"Written by `python -m gcslnf_reproduction report` from the runs in `{source}` (seeds in brackets; "
            f"{settings_text(results)}; {versions_text(results)})."
            + (" †: a configuration that is not the current code's, until its runs are redone (the tables say what "
               "changed)." if any("†" in line for line in lines) else "")
            + (f" {NOT_LEARNED_LEGEND}." if any("∅" in line for line in lines) else ""))  # fmt: skip
    return "\n".join([*lines, "", note])
