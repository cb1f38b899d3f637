"""The results as pictures: per row, each column's final distance with its seeds, the paper's figure beside it, and
the row's no-learning levels (stay, random policy) as reference lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.report.cells import METRIC_NAMES, Levels
from gcslnf_reproduction.report.loading import finals
from gcslnf_reproduction.tables import TableRow
from sb3_gcslnf.algorithms import ALGORITHMS


def finals_figure(row: TableRow, results: Results, levels: Levels, path: Path) -> bool:
    """One panel per metric of ``row``, stacked: a column per algorithm with a dot per seed and its mean ± std, the paper's
    figure (mean ± std) as a diamond beside it, and the stay and random levels as dashed and dotted lines; False,
    and no file, without runs."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    algorithms = [algo for algo in row.all_algorithms if any(len(finals(results, row.name, algo, m)) for m in row.metrics)]
    if not algorithms:
        return False
    width = 0.85 * len(row.all_algorithms) + 2.5  # one panel per metric, stacked: each fits a page's width
    figure, axes = plt.subplots(len(row.metrics), 1, figsize=(width, 3.3 * len(row.metrics)), squeeze=False)
    for axis, metric in zip(axes[:, 0], row.metrics, strict=True):
        for x, algo in enumerate(row.all_algorithms):
            values = finals(results, row.name, algo, metric)
            if len(values):
                axis.scatter(np.full(len(values), x - 0.12), values, s=10, color="C0", alpha=0.6, zorder=3)
                axis.errorbar(x - 0.12, values.mean(), yerr=values.std(), fmt="o", color="C0", capsize=3, zorder=4,
                              label="here" if x == 0 else None)  # fmt: skip
            paper = row.paper[metric].get(algo)
            if paper is not None:
                axis.errorbar(x + 0.12, paper.mean, yerr=paper.std, fmt="D", color="C3", capsize=3, markersize=4,
                              label="paper" if x == 0 else None)  # fmt: skip
        for kind, style in (("stay", "--"), ("random", ":")):
            level = levels.get(row.name, {}).get(kind, {}).get(metric)
            if level is not None:
                axis.axhline(level, color="0.35", linestyle=style, linewidth=1.0, label=f"{kind} {level:.3f}")
        axis.set_xticks(range(len(row.all_algorithms)))
        axis.set_xticklabels([ALGORITHMS[algo].paper_name for algo in row.all_algorithms], rotation=35, ha="right",
                             fontsize=8)  # fmt: skip
        axis.set(title=f"{row.name}: {METRIC_NAMES[metric]}", ylabel=f"final {METRIC_NAMES[metric]}".replace(
            "final final", "final"))  # fmt: skip
        axis.set_ylim(bottom=0)
        axis.grid(axis="y", alpha=0.3)
        axis.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return True
