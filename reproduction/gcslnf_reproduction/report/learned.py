"""Which columns learned anything on each row: a column learned a metric where its mean final value lies below 95%
of the row's stay level (``levels.not_learned``), the paper's columns read against the same levels."""

from __future__ import annotations

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.levels import not_learned
from gcslnf_reproduction.report.cells import METRIC_NAMES, Levels
from gcslnf_reproduction.report.loading import finals
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS


def learned_section(results: Results, levels: Levels) -> str:
    """One line per row and metric with a stay level above 0: the columns here, and the paper's, that learned it."""
    lines = ["### Which columns learned anything", "",
             "A column learned a metric where its mean final value lies below 95% of the row's stay level (an agent "
             "that never moves, on the same final episodes); the paper's figures are read against the same levels.", "",
             "| row | metric | stay / random | learned here | not learned here | learned in the paper |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for row in ROWS.values():
        if row.name not in levels:
            continue
        for metric in row.metrics:
            stay, random = (levels[row.name][kind][metric] for kind in ("stay", "random"))
            if not stay:
                continue
            means = {
                algo: values.mean() for algo in row.all_algorithms if len(values := finals(results, row.name, algo, metric))
            }
            here = [algo for algo, mean in means.items() if not not_learned(mean, stay)]
            paper = [algo for algo, figure in row.paper[metric].items() if not not_learned(figure.mean, stay)]

            def names(algos: list[str]) -> str:
                return ", ".join(ALGORITHMS[algo].paper_name for algo in algos) or "none"

            lines.append(f"| {row.name} | {METRIC_NAMES[metric]} | {stay:.3f} / {random:.3f} | {names(here)} | "
                         f"{names([algo for algo in means if algo not in here])} | {names(paper)} |")  # fmt: skip
    return "\n".join(lines)
