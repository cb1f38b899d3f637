"""Learning curves of result files in the style of the paper's figures 5 and 6: one panel per curve key, one
line per run label, the mean over seeds with a shaded std band."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

Results = dict[tuple[str, str], list[dict[str, Any]]]  # (row, label) -> the result of each seed


def plot_curves(
    results: Results,
    row: str,
    labels: dict[str, str],
    keys: dict[str, str],
    path: Path,
    levels: dict[str, dict[str, float]] | None = None,
) -> bool:
    """Draw ``row``'s curves of each run label (``labels``: label -> legend name) for each curve key (``keys``:
    key -> axis label) into ``path``, with markers at the evaluations, and each key's reference levels (``levels``:
    key -> name -> value, e.g. the row's stay and random levels) as dashed lines; False, and no file, when no label
    has a run with these keys."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    figure, axes = plt.subplots(1, len(keys), figsize=(5 * len(keys), 3.6), squeeze=False)
    drawn = False
    for axis, (key, axis_label) in zip(axes[0], keys.items(), strict=True):
        for label, name in labels.items():
            runs = results.get((row, label), [])
            length = min((len(run["curve"]) for run in runs), default=0)
            if not length or key not in runs[0]["curve"][-1]:
                continue
            steps = np.array([point["steps"] for point in runs[0]["curve"][:length]])
            values = np.array([[point.get(key, np.nan) for point in run["curve"][:length]] for run in runs])
            mean, std = np.nanmean(values, axis=0), np.nanstd(values, axis=0)
            axis.plot(steps, mean, marker="o", markersize=2.5, label=f"{name} ({len(runs)})")
            axis.fill_between(steps, mean - std, mean + std, alpha=0.2)
            drawn = True
        for (level, value), style in zip((levels or {}).get(key, {}).items(), ("--", ":"), strict=False):
            axis.axhline(value, color="0.35", linestyle=style, linewidth=1.0, label=f"{level} {value:.3f}")
        axis.set(title=f"{row}: {axis_label}", xlabel="env steps", ylabel=axis_label)
        axis.grid(alpha=0.3)
        if axis.get_legend_handles_labels()[0]:
            axis.legend(fontsize=8)
    if drawn:
        figure.tight_layout()
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=110)
    plt.close(figure)
    return drawn
