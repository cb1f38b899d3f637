"""Perception or control on LiDAR: GCSL and GCSL-NF given the true pose (x, y, cos and sin of the heading) as
observation and goals, the scan left out (the reading "pose"), beside the grid's cells of the scan reading at the same
budget, and both beside the no-learning levels of the pose reading's episodes.

The rule, fixed before the pose runs were read: a cell learned where its mean lies below 95% of the stay level
(``levels.not_learned``) on a metric. If the pose cells learn and the scan cells do not, the row's difficulty at this
budget is perception from the scan, not navigation.

    python reproduction/benchmarks/sweep.py --algo gcsl --variants pose --rows lidar --results <folder>   # the runs
    python reproduction/benchmarks/lidar_pose.py [--pose <folder>]

Writes reproduction/benchmarks/results/lidar_pose.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.levels import measure, not_learned
from gcslnf_reproduction.readings import READINGS
from gcslnf_reproduction.report import METRIC_NAMES, load_results
from gcslnf_reproduction.report.cells import cell
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import ALGORITHMS

HERE = Path(__file__).parent
GRID = HERE.parent / "grid" / "results"
POSE = HERE / "results" / "sweeps" / "lidar_pose"
OUT = HERE / "results" / "lidar_pose.md"
ALGOS = ("gcsl", "gcslnf")


def learned_cell(runs: list[dict], metric: str, stay: float) -> str:
    """Mean ± std (seeds) of ``metric``, marked "learned" or "not learned" against ``stay``."""
    if not runs:
        return "not run"
    values = np.array([run["final"][metric] for run in runs])
    word = "not learned" if not_learned(float(values.mean()), stay) else "learned"
    return f"{cell(values.mean(), values.std(), False, len(values))}, {word}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pose", type=Path, default=POSE, help="the sweep's results folder of the pose runs")
    args = parser.parse_args()
    row = ROWS["lidar"]
    levels = measure("lidar", READINGS["lidar"]["pose"])
    scan = load_results(GRID)
    lines = [f"# LiDAR: perception or control ({Path(__file__).name})", "",
             f"Final distances after {row.steps // 1000}k env steps, mean ± std over seeds (their number), "
             f"{row.final_episodes} greedy episodes from the grid's reset seeds; the scan cells are the grid's, the "
             f"pose cells the reading \"pose\" (the true pose as observation and goals, no scan). A cell learned "
             f"where its mean lies below 95% of the stay level. {versions_line()}.", "",
             "| column | metric | scan (the grid) | pose | paper (scan) | stay / random |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for algo in ALGOS:
        pose = load_results(args.pose / algo).get(("lidar", f"{algo}-pose"), []) if (args.pose / algo).is_dir() else []
        for metric in row.metrics:
            stay, random = levels["stay"][metric], levels["random"][metric]
            paper = row.paper[metric][algo]
            lines.append(f"| {ALGORITHMS[algo].paper_name} | {METRIC_NAMES[metric]} | "
                         f"{learned_cell(scan.get(('lidar', algo), []), metric, stay)} | {learned_cell(pose, metric, stay)} | "
                         f"{paper.mean:.3f} ± {paper.std:.3f} | {stay:.3f} / {random:.3f} |")  # fmt: skip
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
