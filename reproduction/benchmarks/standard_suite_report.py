"""The standard-suite benchmark's table and learning curves (``standard_suite.py`` runs them), each task beside its
no-learning levels: an agent that never moves (zero action) and a uniform random policy, on the same episodes as the
columns (the curve's 30 and the final 100, from the same reset seeds).

A cell is marked not learned where its mean lies within 5% of the stay level or above it (``levels.not_learned``);
success is the share of final episodes that end at the goal. Core-hours: the CPU time of training and evaluation,
one core a run.

    python reproduction/benchmarks/standard_suite_report.py [--results <folder>] [--levels]

Writes reproduction/benchmarks/results/standard_suite.md and .png (``--levels`` measures the levels anew,
else they are read from the results folder's levels.json, measured there the first time).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from gcslnf_reproduction.levels import FixedPolicy, RandomPolicy, not_learned
from gcslnf_reproduction.report.cells import NOT_LEARNED_MARK, cell
from gcslnf_reproduction.suite import ALGOS, CURVE_EPISODES, CURVE_SEED, FINAL_EPISODES, FINAL_SEED, TASKS
from sb3_gcslnf import evaluate_final_distance
from sb3_gcslnf.zoo.suite import register_env

RESULTS = Path(__file__).parent / "results" / "standard_suite"

NAMES = {"gcslnf": "GCSL-NF", "gcsl": "GCSL", "her_sac": "SAC + HER", "her_sac_learned": "SAC + HER, p_phi"}
EVALUATIONS = {"curve": (CURVE_EPISODES, CURVE_SEED), "final": (FINAL_EPISODES, FINAL_SEED)}


def measure_levels(env_id: str) -> dict[str, dict[str, float]]:
    """ "stay" / "random" -> "curve" / "final" -> mean final distance on those episodes (and "final_success")."""
    register_env(env_id)
    env = gym.make(env_id)
    space = env.action_space
    assert isinstance(space, gym.spaces.Box)  # the suite's tasks have Box actions
    levels: dict[str, dict[str, float]] = {}
    for kind in ("stay", "random"):
        levels[kind] = {}
        for evaluation, (episodes, seed) in EVALUATIONS.items():
            policy = FixedPolicy(np.zeros(space.shape, space.dtype)) if kind == "stay" else RandomPolicy(space, seed)
            metrics = evaluate_final_distance(policy, env, episodes, seed=seed)  # type: ignore[arg-type]
            levels[kind][evaluation] = float(metrics["distance"].mean())
            if evaluation == "final" and "is_success" in metrics:
                levels[kind]["final_success"] = float(metrics["is_success"].mean())
    return levels


def load_runs(results: Path) -> dict[tuple[str, str], list[dict[str, Any]]]:
    """(task, column) -> its finished runs of the zoo entries as they are, by seed (a variant's runs are left out)."""
    runs: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for path in sorted(results.glob("*/*__seed*.json")):
        run = json.loads(path.read_text())
        if not run.get("variant"):
            runs.setdefault((run["env"], run["algo"]), []).append(run)
    return runs


def table(runs: dict[tuple[str, str], list[dict[str, Any]]], levels: dict[str, Any]) -> list[str]:
    lines = ["| task | env steps | " + " | ".join(NAMES[algo] for algo in ALGOS) + " | stay / random |",
             "|---|---|" + "---|" * len(ALGOS) + "---|"]  # fmt: skip
    for env_id in TASKS:
        if not any((env_id, algo) in runs for algo in ALGOS):
            continue
        stay, random = levels[env_id]["stay"]["final"], levels[env_id]["random"]["final"]
        cells, steps = [], set()
        for algo in ALGOS:
            found = runs.get((env_id, algo), [])
            steps |= {run["steps"] for run in found}
            distances = np.array([run["final"]["distance"] for run in found])
            if not len(distances):
                cells.append("not run")
                continue
            success = np.mean([run["final"].get("is_success", np.nan) for run in found])
            mark = NOT_LEARNED_MARK if not_learned(float(distances.mean()), stay) else ""
            cells.append(f"{cell(distances.mean(), distances.std(), False, len(distances))}{mark}, {success:.0%}")
        budget = ", ".join(f"{n / 1000:g}k" for n in sorted(steps))
        lines.append(f"| {env_id} | {budget} | " + " | ".join(cells) + f" | {stay:.3f} / {random:.3f} |")
    return lines


def cost(runs: dict[tuple[str, str], list[dict[str, Any]]]) -> list[str]:
    """Core-hours by task and column."""
    lines = ["| task | " + " | ".join(NAMES[algo] for algo in ALGOS) + " | all |", "|---|" + "---|" * (len(ALGOS) + 1)]
    for env_id in TASKS:
        hours = [sum(run["cpu_seconds"] for run in runs.get((env_id, algo), [])) / 3600 for algo in ALGOS]
        if any(hours):
            lines.append(f"| {env_id} | " + " | ".join(f"{h:.2f}" for h in hours) + f" | {sum(hours):.2f} |")
    return lines


def figure(runs: dict[tuple[str, str], list[dict[str, Any]]], levels: dict[str, Any], path: Path) -> None:
    """One panel per task: each column's curve (mean over seeds, the band their std), stay and random as lines."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    tasks = [env_id for env_id in TASKS if any((env_id, algo) in runs for algo in ALGOS)]
    figure, axes = plt.subplots(1, len(tasks), figsize=(4.6 * len(tasks), 3.6), squeeze=False)
    for axis, env_id in zip(axes[0], tasks, strict=True):
        for index, algo in enumerate(ALGOS):
            found = runs.get((env_id, algo), [])
            if not found:
                continue
            length = min(len(run["curve"]) for run in found)
            steps = np.array([point["steps"] for point in found[0]["curve"][:length]]) / 1000
            values = np.array([[point["distance"] for point in run["curve"][:length]] for run in found])
            mean, std = values.mean(axis=0), values.std(axis=0)
            axis.plot(steps, mean, color=f"C{index}", label=f"{NAMES[algo]} ({len(found)})")
            axis.fill_between(steps, mean - std, mean + std, color=f"C{index}", alpha=0.2)
        for kind, style in (("stay", "--"), ("random", ":")):
            axis.axhline(levels[env_id][kind]["curve"], color="0.35", linestyle=style, linewidth=1.0, label=kind)
        axis.set(title=env_id, xlabel="env steps (thousands)", ylabel="final distance to the goal")
        axis.set_ylim(bottom=0)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--levels", action="store_true", help="measure the no-learning levels anew")
    args = parser.parse_args()
    runs = load_runs(args.results)
    levels_file = args.results / "levels.json"
    levels = {} if args.levels or not levels_file.exists() else json.loads(levels_file.read_text())
    for env_id in TASKS:
        if env_id not in levels and any((env_id, algo) in runs for algo in ALGOS):
            levels[env_id] = measure_levels(env_id)
    levels_file.write_text(json.dumps(levels, indent=1, sort_keys=True) + "\n")
    commits = sorted({run["commit"] for found in runs.values() for run in found})
    versions = next(iter(runs.values()))[0]["versions"] if runs else {}
    lines = ["Final distance to the goal, mean ± std over seeds (their number), on 100 greedy episodes from fixed reset "
             f"seeds, then the share of them that succeed; {NOT_LEARNED_MARK.strip()}: within 5% of the stay level or "
             "above it. Each column is the package's rl-zoo3 entry for the task.", "", *table(runs, levels), "",
             "Core-hours (CPU time of training and evaluation, one core a run):", "", *cost(runs), "",
             f"Made by `standard_suite.py` (runs) and `standard_suite_report.py`, from the commit(s) {', '.join(commits)}; "
             + ", ".join(f"{name} {version}" for name, version in versions.items()) + "."]  # fmt: skip
    (args.results.parent / "standard_suite.md").write_text("\n".join(lines) + "\n")
    if runs:
        figure(runs, levels, args.results.parent / "standard_suite.png")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
