"""The paper's claims at two budgets: the grid's (30k or 50k env steps) and five times it (150k; LiDAR and the
pusher 250k; Fetch Push 300k), beside the paper's figures and the rows' no-learning levels.

The claims of sections 5.3 and 5.4, each read by a rule fixed before the runs at 5x were read:

- "superior" (obstacle, four-room, LiDAR, pusher): GCSL-NF's mean final distance is below every other paper
  column's that ran at that budget, on every metric of the row (the pusher's claim is the puck's); at 5x, before
  GCSL, W-GCSL and HER DQN have all run there, the verdict reads "so far";
- "improves" (car four-room: only HER DDPG, CGCRL and GCSL-NF improve, GCSL does not; Fetch Push: GCSL-NF and
  CGCRL learn, GCSL and HER DDPG do not): a column improves where its mean lies below 95% of the row's stay level
  (``levels.not_learned``), on the row's first metric; at 5x on the car four-room, before HER DDPG has run there,
  the verdict reads "so far".

Then the budget at which the baseline columns come closest to the paper's: at every curve point (20 greedy episodes
every 2,500 env steps) of the 5x runs of GCSL, W-GCSL and HER DQN, the calibration's score, the mean over these
columns of |log(ours / paper)| with ours the mean over seeds, and at the point of lowest score whether GCSL-NF's
curve lies below theirs.

    python reproduction/benchmarks/budget_claims.py

Writes reproduction/benchmarks/results/budget_claims.md and .json.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.levels import load_levels, not_learned
from gcslnf_reproduction.report import METRIC_NAMES, load_results
from gcslnf_reproduction.report.cells import cell
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import ALGORITHMS

REPRODUCTION = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).parent / "results" / "budget_claims"
GRID = REPRODUCTION / "grid" / "results"
FIVE_TIMES = {  # row -> the folders of its runs at 5x the budget
    "obstacle": [REPRODUCTION / "grid" / "budget_150k" / "results"],
    "four_room": [REPRODUCTION / "grid" / "budget_150k" / "results"],
    "car_four_room": [REPRODUCTION / "grid" / "budget_150k" / "results"],
    "lidar": [REPRODUCTION / "grid" / "budget_250k" / "results"],
    "pusher": [REPRODUCTION / "grid" / "budget_250k" / "results"],
    "fetch_push": [
        Path(__file__).parent / "results" / "sweeps" / "fetch_push_budget" / algo for algo in ("gcslnf", "her_ddpg", "crl")
    ],
}
SUPERIOR = ("obstacle", "four_room", "lidar", "pusher")
# the paper's columns planned at 5x beside GCSL-NF: a verdict before they have all run says "so far"
FIVE_TIMES_COLUMNS = {"obstacle": ("gcsl", "wgcsl", "her_dqn"), "four_room": ("gcsl", "wgcsl", "her_dqn"),
                      "car_four_room": ("her_ddpg",)}  # fmt: skip
IMPROVES = {
    "car_four_room": (("gcslnf", "her_ddpg", "crl"), ("gcsl",)),
    "fetch_push": (("gcslnf", "crl"), ("gcsl", "her_ddpg")),
}
CALIBRATED = ("gcsl", "wgcsl", "her_dqn")  # the baseline columns the closest budget is read on


def runs_of(folders: list[Path]) -> dict[tuple[str, str], list[dict]]:
    """(row, algo) -> the runs of ``folders`` (the default variant only)."""
    found: dict[tuple[str, str], list[dict]] = {}
    for folder in folders:
        for (row, label), runs in load_results(folder).items() if folder.is_dir() else ():
            if "-" not in label:
                found.setdefault((row, label), []).extend(runs)
    return found


def figure(runs: list[dict], metric: str) -> str:
    values = np.array([run["final"][metric] for run in runs])
    return cell(values.mean(), values.std(), False, len(values)) if len(values) else "not run"


def steps_of(runs: dict[tuple[str, str], list[dict]], row: str) -> str:
    steps = sorted({run["configuration"]["steps"] for (name, _), found in runs.items() if name == row for run in found})
    return " / ".join(f"{step // 1000}k" for step in steps) or "no runs"


def so_far(verdict: str, missing: list[str]) -> str:
    """The verdict, read "so far" while a planned column is ``missing``."""
    return f"{verdict} so far (not yet run: {', '.join(missing)})" if missing else verdict


def superior(row: str, runs: dict[tuple[str, str], list[dict]], planned: tuple[str, ...] = ()) -> tuple[str, str]:
    """Whether GCSL-NF's mean is below every other paper column's run here, on every metric: the verdict and the
    closest rival per metric; "so far" while a column of ``planned`` has not run."""
    mine = runs.get((row, "gcslnf"), [])
    if not mine:
        return "not run", ""
    verdicts, rivals = [], []
    for metric in ROWS[row].metrics if row != "pusher" else ("puck_distance",):
        means = {algo: np.mean([run["final"][metric] for run in found]) for algo in ROWS[row].algorithms
                 if (found := runs.get((row, algo)))}  # fmt: skip
        others = {algo: mean for algo, mean in means.items() if algo != "gcslnf"}
        if not others:
            return "no other column ran", ""
        missing = [ALGORITHMS[algo].paper_name for algo in planned if algo not in others]
        best = min(others, key=others.__getitem__)
        verdicts.append(means["gcslnf"] < others[best])
        rivals.append(f"{METRIC_NAMES[metric]}: GCSL-NF {means['gcslnf']:.3f}, best other {ALGORITHMS[best].paper_name} "
                      f"{others[best]:.3f} (of {', '.join(ALGORITHMS[algo].paper_name for algo in others)})")  # fmt: skip
    verdict = "holds" if all(verdicts) else "does not hold"
    return so_far(verdict, missing), "; ".join(rivals)


def improves(
    row: str, runs: dict[tuple[str, str], list[dict]], levels: dict, planned: tuple[str, ...] = ()
) -> tuple[str, str]:
    """Whether the columns the paper says improve do, and those it says do not, do not (first metric); "so far" while a
    column of ``planned`` has not run."""
    metric, (learn, fail) = ROWS[row].metrics[0], IMPROVES[row]
    stay = levels[row]["stay"][metric]
    seen = {
        algo: np.mean([run["final"][metric] for run in runs[row, algo]]) for algo in (*learn, *fail) if (row, algo) in runs
    }
    if not seen:
        return "not run", ""
    right = [not not_learned(seen[algo], stay) for algo in learn if algo in seen]
    right += [not_learned(seen[algo], stay) for algo in fail if algo in seen]
    detail = ", ".join(f"{ALGORITHMS[algo].paper_name} {mean:.3f}{' (learned)' if not not_learned(mean, stay) else ''}"
                       for algo, mean in seen.items())  # fmt: skip
    missing = [ALGORITHMS[algo].paper_name for algo in planned if (row, algo) not in runs]
    return so_far("holds" if all(right) else "does not hold", missing), f"{detail}; stay {stay:.3f}"


def closest_budget(row: str, runs: dict[tuple[str, str], list[dict]]) -> str:
    """The curve point where GCSL, W-GCSL and HER DQN come closest to the paper's figures, and GCSL-NF there."""
    curves = {}
    for algo in (*CALIBRATED, "gcslnf"):
        found = runs.get((row, algo), [])
        if not found:
            return f"not yet: no 5x runs of {ALGORITHMS[algo].paper_name}"
        length = min(len(run["curve"]) for run in found)
        steps = [point["steps"] for point in found[0]["curve"][:length]]
        curves[algo] = (steps, np.mean([[point["distance"] for point in run["curve"][:length]] for run in found], axis=0))
    length = min(len(values) for _, values in curves.values())
    paper = {algo: ROWS[row].paper["distance"][algo].mean for algo in CALIBRATED}
    scores = np.mean([np.abs(np.log(curves[algo][1][:length] / paper[algo])) for algo in CALIBRATED], axis=0)
    best = int(np.argmin(scores))
    at = {algo: curves[algo][1][best] for algo in curves}
    below = all(at["gcslnf"] < at[algo] for algo in CALIBRATED)
    cells = ", ".join(f"{ALGORITHMS[algo].paper_name} {value:.3f}" for algo, value in at.items())
    return (f"{curves['gcslnf'][0][best] // 1000}k env steps (score {scores[best]:.3f}): {cells}; GCSL-NF below the "
            f"three there: {'yes' if below else 'no'}")  # fmt: skip


def cost(folders: list[Path]) -> str:
    """The training time of the 5x runs: core-hours in all (one core a run), and by column."""
    by_algo: dict[str, list[float]] = {}
    for (_, algo), runs in runs_of(sorted(set(folders))).items():
        by_algo.setdefault(algo, []).extend(run["learn_seconds"] / 3600 for run in runs)
    total = sum(sum(hours) for hours in by_algo.values())
    parts = ", ".join(f"{ALGORITHMS[algo].paper_name} {np.mean(hours):.2f} h a run ({len(hours)})"
                      for algo, hours in sorted(by_algo.items()))  # fmt: skip
    return f"{total:.1f} core-hours of training in {sum(map(len, by_algo.values()))} runs at 5x: {parts}"


def main() -> None:
    levels = load_levels()
    grid = load_results(GRID)
    lines = [f"# The paper's claims at two budgets ({Path(__file__).name})", "",
             f"Final distances, mean ± std over seeds (their number); the grid's runs at its budget, the 5x runs of "
             f"the columns that ran at 5x. {versions_line()}.", "",
             "| claim | row | budget | GCSL-NF | paper's GCSL-NF | stay / random | verdict | reading |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    record = {}
    for row in (*SUPERIOR, *IMPROVES):
        metric = ROWS[row].metrics[0] if row != "pusher" else "puck_distance"
        claim = "GCSL-NF superior" if row in SUPERIOR else "the paper's columns improve or not"
        for name, runs in (("grid", grid), ("5x", runs_of(FIVE_TIMES[row]))):
            planned = FIVE_TIMES_COLUMNS.get(row, ()) if name == "5x" else ()
            verdict, reading = superior(row, runs, planned) if row in SUPERIOR else improves(row, runs, levels, planned)
            paper, level = ROWS[row].paper[metric]["gcslnf"], levels[row]
            lines.append(f"| {claim} | {row} | {steps_of(runs, row)} | {figure(runs.get((row, 'gcslnf'), []), metric)} | "
                         f"{paper.mean:.3f} ± {paper.std:.3f} | {level['stay'][metric]:.3f} / "
                         f"{level['random'][metric]:.3f} | {verdict} | {reading} |")  # fmt: skip
            record[f"{row}/{name}"] = {"verdict": verdict, "reading": reading}
    lines += ["", "The budget at which the baseline columns come closest to the paper's (5x curves):", ""]
    for row in ("obstacle", "four_room"):
        text = closest_budget(row, runs_of(FIVE_TIMES[row]))
        lines.append(f"- {row}: {text}")
        record[f"{row}/closest"] = text
    spent = cost([folder for row, folders in FIVE_TIMES.items() if row != "fetch_push" for folder in folders])
    lines += ["", f"Cost (the runs' own training time, evaluations left out): {spent}."]
    record["cost"] = spent
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "budget_claims.md").write_text("\n".join(lines) + "\n")
    (RESULTS / "budget_claims.json").write_text(json.dumps(record, indent=1) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
