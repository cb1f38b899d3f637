"""GCSL-NF's learning curves before and after issue 11's changes of its defaults: one PNG per row, and a table
of the final distances.

    python reproduction/benchmarks/probes/before_after.py [--seeds 0 1 2]

It trains nothing: it reads the committed result files of GCSL-NF's runs under three sets of defaults, where
a row has them:

- one update per env step, uniform hindsight offsets (the issue's start): ``sweeps/train_freq1``, on point
  mass, obstacle and four-room only;
- one update per 4 env steps, uniform offsets: ``sweeps/gcslnf_uniform_offsets`` (the same three rows) and the
  ``uniform`` variant of ``sweeps/gcslnf`` (LiDAR, pusher, the cars); today's default with Box actions;
- one update per 4 env steps, geometric offsets (0.9): the grid's ``runs``, today's default with Discrete
  actions; for the cars, the runs of ``sweeps/gcslnf`` made while it was their default too.

Each line's legend is read from its runs' configurations. Writes reproduction/benchmarks/results/before_after/<row>.png and
reproduction/benchmarks/results/before_after.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results, plot_curves
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.report import METRIC_NAMES, load_results
from gcslnf_reproduction.tables import ROWS

RESULTS = Path(__file__).parents[1] / "results"
ROW_NAMES = ("point_mass", "obstacle", "four_room", "lidar", "pusher", "car_point_mass", "car_four_room")
SOURCES = (  # (folder under reproduction/benchmarks/results, run label), oldest first
    ("sweeps/train_freq1", "gcslnf"),
    ("sweeps/gcslnf_uniform_offsets", "gcslnf"),
    ("sweeps", "gcslnf-uniform"),
    ("sweeps", "gcslnf"),  # the cars' runs with geometric offsets, their default until uniform became Box's
    ("runs", "gcslnf"),
)


def settings_label(run: dict) -> str:
    """The two defaults issue 11 changed, as a run's configuration records them."""
    hyperparameters = run["configuration"]["hyperparameters"]
    every, _ = hyperparameters["train_freq"]
    offsets = hyperparameters.get("future_discount")
    drawn = "uniform offsets" if offsets is None else f"geometric offsets ({offsets})"
    return f"one update per {'' if every == 1 else f'{every} '}env step{'s' if every > 1 else ''}, {drawn}"


def load_sources() -> list[tuple[Results, str]]:
    """Each source's result files, loaded once (its ``gcslnf`` subfolder where it has one), with its run label."""
    loaded = []
    for folder, label in SOURCES:
        source = RESULTS / folder / "gcslnf"
        loaded.append((load_results(source if source.is_dir() else RESULTS / folder), label))
    return loaded


def lines_of(row: str, seeds: set[int], sources: list[tuple[Results, str]]) -> dict[str, list[dict]]:
    """settings label -> the runs of those settings on ``row`` (the seeds asked for), oldest settings first."""
    lines: dict[str, list[dict]] = {}
    for results, label in sources:
        runs = [run for run in results.get((row, label), []) if run["configuration"]["seed"] in seeds]
        if runs:
            lines.setdefault(settings_label(runs[0]), runs)
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    args = parser.parse_args()
    text = [
        f"# GCSL-NF before and after the defaults' changes ({Path(__file__).name})",
        "",
        f"Final evaluation (100 greedy episodes with fixed seeds) at each row's budget, mean ± std over seeds "
        f"{', '.join(map(str, args.seeds))} (their number in brackets); {versions_line()}. One PNG per row in "
        "before_after/ (20 greedy episodes per point).",
        "",
        "| row | settings | final distance per metric (seeds) |",
        "|---|---|---|",
    ]
    sources = load_sources()
    for row in ROW_NAMES:
        lines = lines_of(row, set(args.seeds), sources)
        metrics = {metric: METRIC_NAMES[metric] for metric in ROWS[row].metrics}
        results = {(row, settings): runs for settings, runs in lines.items()}
        plot_curves(results, row, {settings: settings for settings in lines}, metrics, RESULTS / "before_after" / f"{row}.png")
        steps = f"{row} ({ROWS[row].steps} steps)"
        for settings, runs in lines.items():
            cells = []
            for metric, name in metrics.items():
                values = np.array([run["final"][metric] for run in runs])
                cells.append(f"{name} {values.mean():.3f} ± {values.std():.3f}")
            text.append(f"| {steps} | {settings} | {'; '.join(cells)} ({len(runs)}) |")
        paper = [f"{name} {ROWS[row].paper[metric]['gcslnf'].mean:.3f} ± {ROWS[row].paper[metric]['gcslnf'].std:.3f}"
                 for metric, name in metrics.items()]  # fmt: skip
        text.append(f"| {steps} | the paper's GCSL-NF | {'; '.join(paper)} (5) |")
    output = "\n".join(text) + "\n"
    print(output)
    (RESULTS / "before_after.md").write_text(output)


if __name__ == "__main__":
    main()
