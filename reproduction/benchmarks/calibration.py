"""Calibrating an under-specified env on the paper's baseline columns: every reading the text allows, its cheap
gates, and (from the sweep's runs) its score.

The paper's text leaves the LiDAR, pusher and car envs open in places (start pose, goal heading, sensor range;
the puck's region, the end effector's body; what the car's brake does); its baseline columns are the only
measurements of them. For each reading of ``gcslnf_reproduction.readings.READINGS`` this script measures,
without any RL:

- the levels of the random, the stay (no-move) and the scripted policy (100 episodes, reset seeds 10_000 + i);
- LiDAR: behaviour cloning of the scripted policy from (scan, goal scan) with the paper's [400, 300] network
  (``--episodes`` scripted episodes, 90% to train, ``--steps`` Adam steps): held-out accuracy and the final
  distances when the clone drives (100 episodes);
- pusher: the share of random episodes that move the puck by more than 0.01, and the mean displacement.

Then the RL part: ``reproduction/benchmarks/sweep.py --variants <reading>`` runs the row's baseline columns (``CALIBRATED``:
GCSL, W-GCSL and HER DQN on LiDAR and the pusher; GCSL and HER DDPG on the car four-room) on each reading (3
seeds, the row's budget; results under the row's folder of ``reproduction/benchmarks/results/sweeps``, or ``--runs``). The
score of a reading, fixed before any run:

    score = mean over the row's metrics m and its scored columns c of |log(ours(m, c) / paper(m, c))|

with ours the mean over seeds of the final distance; lower is better (0: every baseline cell as the paper's).
Only readings whose every scored column has its ``SEEDS`` runs are scored; until then a cell is the mean of the
runs finished so far (the table's "runs" column counts them). GCSL-NF never enters the score. Every term is >= 0,
so the columns that have their runs bound a reading's score from below (the others' terms taken as 0): a reading
whose bound is above a scored reading's score cannot be the best, and its other columns need no runs (the table's
"out"). A reading that differs from another only in the unit of a reported metric (``REPORTING_ONLY``: the same
runs, other numbers) has that reading's runs, their figures rescaled.

Beside each score, the same score of two agents that learn nothing: the reading's stay and random levels in place of
every scored column's figures (how close an agent that never moves, or moves at random, comes to the paper's baseline
figures under that reading). Where a reading scores as its stay agent does, the score tells where the reading puts the
no-learning level, not what the columns learned. The table marks the readings added after the first scores (``ADDED``).

    python reproduction/benchmarks/calibration.py --rows lidar pusher car_four_room [--episodes 300 --steps 3000] [--runs DIR]

The levels and gates need no RL run and do not change as runs finish: each is kept from the row's json where it
was measured on the same env (its resolved arguments, the registration's defaults included) with the same
``--episodes`` and ``--steps`` (``--remeasure`` measures them again), so the table is rewritten in seconds after a
run.

Writes reproduction/benchmarks/results/calibration/<row>.{md,json}.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Collection
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from gcslnf_reproduction.identity import env_configuration, plain
from gcslnf_reproduction.instruments.cloning import goal_conditioned_policy, predicted_actions, train_classifier
from gcslnf_reproduction.instruments.rollout import play_episodes, run_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.readings import FORMER_UNITS, LIDAR, READINGS, reporting_factors
from gcslnf_reproduction.report import load_results
from gcslnf_reproduction.spec import CURVE_SEED
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import configure_torch_for_small_networks
from sb3_gcslnf.envs import ENVIRONMENTS
from sb3_gcslnf.envs.point_mass import STAY as PUSHER_STAY

REPOSITORY = Path(__file__).resolve().parents[2]
RESULTS = Path(__file__).parent / "results" / "calibration"
SWEEPS = Path(__file__).parent / "results" / "sweeps"
SEEDS = 3  # runs per scored cell before a reading is scored
NAMES = {"gcsl": "GCSL", "wgcsl": "W-GCSL", "her_dqn": "HER DQN", "her_ddpg": "HER DDPG"}
# the readings added after their row's first scores were known (readings.py's history: LiDAR was first scored on
# its first five readings in half-sides, the pusher on the registration then, now goal_inside; the car's two together)
LATER, CHOSEN = "after the row's first scores were known", "after its default was chosen"
MARKS = {LATER: "†", CHOSEN: "‡"}
ADDED = {
    "lidar": {"three_blocks": LATER, **{f"{name}_side_unit": LATER for name in LIDAR}, "raw_scan": CHOSEN, "pose": CHOSEN},
    "pusher": {"default": LATER},  # goal_region="map", added as goal_map
}


class Calibrated(NamedTuple):
    """How one row is calibrated: its scored baseline columns (GCSL-NF never is one), the folder of their runs
    under the sweeps' results, and the action of its env that stays put."""

    scored: tuple[str, ...]
    runs: str
    stay: Callable[[Any, dict[str, np.ndarray]], Any]


CALIBRATED = {
    "lidar": Calibrated(("gcsl", "wgcsl", "her_dqn"), "calibration", lambda env, obs: 4),
    "pusher": Calibrated(("gcsl", "wgcsl", "her_dqn"), "calibration", lambda env, obs: PUSHER_STAY),
    # the continuous counterparts of the discrete rows' scored columns (the paper's third, CGCRL, is not scored)
    "car_four_room": Calibrated(("gcsl", "her_ddpg"), "car_four_room_readings", lambda env, obs: np.zeros(4)),
}


def levels(row: str, kwargs: dict[str, Any], episodes: int = 100) -> dict[str, dict[str, float]]:
    """Mean final distances of the random, the stay and the scripted policy on one reading."""
    entry = ENVIRONMENTS[ROWS[row].env_id]
    policies = {"random": None, "stay": CALIBRATED[row].stay, "scripted": entry.scripted_policy}
    return {name: {key: float(values.mean()) for key, values in run_episodes(entry.id, policy, episodes, CURVE_SEED,
                                                                             **kwargs).items()}
            for name, policy in policies.items()}  # fmt: skip


def lidar_cloning(kwargs: dict[str, Any], episodes: int, steps: int, seed: int = 0) -> dict[str, float]:
    """Held-out accuracy of a clone of the scripted policy from (scan, goal scan), and where it drives to."""
    entry = ENVIRONMENTS["sb3_gcslnf/LidarNav-v0"]
    played = [step for steps in play_episodes(entry.id, entry.scripted_policy, episodes, 0, **kwargs) for step in steps]
    inputs = [np.concatenate([step.observation["observation"], step.observation["desired_goal"]]) for step in played]
    actions = [step.action for step in played]
    x, y = np.array(inputs, dtype=np.float32), np.array(actions)
    split = int(0.9 * len(y))
    net = train_classifier(x[:split], y[:split], steps, seed)
    accuracy = float((predicted_actions(net, x[split:]) == y[split:]).mean())
    finals = run_episodes(entry.id, goal_conditioned_policy(net), 100, CURVE_SEED, **kwargs)
    return {"held_out_accuracy": accuracy, **{f"clone_{key}": float(v.mean()) for key, v in finals.items()}}


def puck_moves(kwargs: dict[str, Any], episodes: int = 200, seed: int = 0) -> dict[str, float]:
    """The share of random episodes that move the puck by more than 0.01, and the mean displacement."""
    moved = [
        float(np.linalg.norm(steps[-1].next_observation["observation"][2:] - steps[0].observation["observation"][2:]))
        for steps in play_episodes("sb3_gcslnf/Pusher-v0", None, episodes, CURVE_SEED, action_seed=seed, **kwargs)
    ]
    return {"moved_share": float(np.mean(np.array(moved) > 0.01)), "mean_displacement": float(np.mean(moved))}


def source_of(row: str, reading: str) -> str:
    """The reading whose runs ``reading`` has: the one that resolves to its env with the ``REPORTING_ONLY``
    keywords at their former default, at which the runs were made (itself where they are there, or where no
    reading is its env at them: a reading added since has runs in its own unit)."""
    resolved = {name: resolved_env(row, kwargs) for name, kwargs in READINGS[row].items()}
    former = {key: value for key, value in FORMER_UNITS.items() if key in resolved[reading]}
    recorded = {**resolved[reading], **former}
    if resolved[reading] == recorded:
        return reading
    return next((name for name, env in resolved.items() if env == recorded), reading)


def runs_of(row: str, reading: str) -> tuple[str, dict[str, float]]:
    """The reading whose runs ``reading`` has, and metric -> the factor from that reading's figures to its own
    (none for a reading that has its own runs)."""
    source = source_of(row, reading)
    return source, reporting_factors(ROWS[row].env_id, READINGS[row][reading], READINGS[row][source])


def score(row: str, reading: str, runs: Path) -> tuple[float | None, float, dict[str, float], dict[str, int]]:
    """The reading's score (None until every scored cell has its ``SEEDS`` runs), its lower bound from the columns
    that have them, our mean of each scored cell over the runs finished so far, and how many runs each column has."""
    cells, seeds = {}, {}
    source, factors = runs_of(row, reading)
    for algo in CALIBRATED[row].scored:
        results = load_results(runs / algo) if (runs / algo).exists() else {}
        found = results.get((row, algo if source == "default" else f"{algo}-{source}"), [])
        seeds[algo] = len(found)
        for metric in ROWS[row].metrics:
            if found:
                mean = float(np.mean([run["final"][metric] for run in found]))
                cells[f"{algo}/{metric}"] = factors.get(metric, 1.0) * mean
    bound = score_of(row, cells, [algo for algo, found in seeds.items() if found >= SEEDS])
    return (bound if min(seeds.values()) >= SEEDS else None), bound, cells, seeds


def score_of(row: str, cells: dict[str, float], counted: Collection[str]) -> float:
    """The score of ``cells`` ("<column>/<metric>" -> our figure): the mean over the row's metrics m and scored
    columns c of |log(cells[c/m] / paper(m, c))|, the terms of a column not in ``counted`` taken as 0."""
    with np.errstate(divide="ignore"):  # a cell at 0, where the paper's is not, is infinitely far: never the best
        gaps = [abs(np.log(cells[f"{algo}/{metric}"] / ROWS[row].paper[metric][algo].mean)) if algo in counted else 0.0
                for algo in CALIBRATED[row].scored for metric in ROWS[row].metrics]  # fmt: skip
    return float(np.mean(gaps))


def level_score(row: str, level: dict[str, float]) -> float:
    """The score of an agent whose final distances are ``level`` (metric -> distance) in every scored column."""
    scored = CALIBRATED[row].scored
    return score_of(row, {f"{algo}/{metric}": level[metric] for algo in scored for metric in ROWS[row].metrics}, scored)


def score_cell(measured: dict[str, Any], best: float) -> str:
    """A reading's score, or the bound of one not yet scored ("out" where it cannot beat the best score ``best``)."""
    if measured["score"] is not None:
        return f"{measured['score']:.3f}"
    if measured["bound"] > best:
        return f">= {measured['bound']:.3f}, out"
    return f">= {measured['bound']:.3f}" if measured["bound"] > 0 else "—"


def gate(row: str, kwargs: dict[str, Any], args: argparse.Namespace) -> dict[str, float]:
    """The row's cheap gate before any RL (none for the car)."""
    if row == "lidar":
        return lidar_cloning(kwargs, args.episodes, args.steps)
    return puck_moves(kwargs) if row == "pusher" else {}


def gate_cell(row: str, measured: dict[str, float], metrics: tuple[str, ...]) -> str:
    """The gate's figures in the table."""
    if row == "lidar":
        clone = " / ".join(f"{measured[f'clone_{metric}']:.3f}" for metric in metrics)
        return f"{measured['held_out_accuracy']:.2f}, {clone}"
    return f"{measured['moved_share']:.2f}, {measured['mean_displacement']:.3f}" if row == "pusher" else "—"


def table(row: str, measured: dict[str, dict[str, Any]], best: float) -> str:
    metrics, scored = ROWS[row].metrics, CALIBRATED[row].scored
    names = " / ".join(metric.removesuffix("_distance") for metric in metrics)
    gate_name = {"lidar": "clone accuracy, clone drives to", "pusher": "random moves the puck, mean displacement"}
    columns = " / ".join(NAMES[algo] for algo in scored)
    lines = [f"| reading | env kwargs | random ({names}) | stay | scripted | {gate_name.get(row, 'gate')} | {columns} "
             "| runs | score | stay's score | random's score |", "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for reading, m in measured.items():
        level = {name: " / ".join(f"{m['levels'][name][metric]:.3f}" for metric in metrics) for name in m["levels"]}
        cells = m["cells"]
        ours = "; ".join(" / ".join(f"{cells[f'{algo}/{metric}']:.3f}" if f"{algo}/{metric}" in cells else "—"
                                    for algo in scored) for metric in metrics)  # fmt: skip
        runs = " / ".join(str(m["seeds"][algo]) for algo in scored) + (
            f" ({m['runs_of']}'s)" if m["runs_of"] != reading else ""
        )
        gates = gate_cell(row, m["gate"], metrics)
        name = f"{reading} {MARKS[m['added']]}" if m["added"] else reading
        lines.append(f"| {name} | `{m['kwargs'] or 'registered'}` | {level['random']} | {level['stay']} | "
                     f"{level['scripted']} | {gates} | {ours} | {runs} | {score_cell(m, best)} | "
                     f"{m['stay_score']:.3f} | {m['random_score']:.3f} |")  # fmt: skip
    paper = "; ".join(" / ".join(f"{ROWS[row].paper[metric][algo].mean:.3f}" for algo in scored) for metric in metrics)
    lines.append(f"| paper | | | | | | {paper} | 5 | 0 | | |")
    marked = [f"{mark} added {when}" for when, mark in MARKS.items() if any(m["added"] == when for m in measured.values())]
    return "\n".join(lines + (["", "; ".join(marked) + "."] if marked else []))


def resolved_env(row: str, kwargs: dict[str, Any]) -> dict[str, Any]:
    """The env a reading builds: its keywords over the registration's and the signature's defaults (as in a json),
    so that a reading measured before a default changed is not taken for the same one after."""
    return plain(env_configuration(ROWS[row].env_id, kwargs))


def kept_measurements(row: str, args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    """reading -> its levels and gate from the row's json, where they were measured on the same env (its resolved
    arguments) with the same ``--episodes`` and ``--steps`` (they need no RL run, and the LiDAR gates take
    minutes)."""
    path = RESULTS / f"{row}.json"
    if not path.exists():
        return {}
    previous = json.loads(path.read_text())
    if (previous["args"]["episodes"], previous["args"]["steps"]) != (args.episodes, args.steps):
        return {}
    return {reading: {"levels": entry["levels"], "gate": entry["gate"]}
            for reading, entry in previous["readings"].items()
            if reading in READINGS[row] and resolved_env(row, READINGS[row][reading]) == entry.get("env")}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", nargs="+", choices=list(READINGS), default=list(READINGS))
    parser.add_argument("--readings", nargs="+", help="default: every reading of each row")
    parser.add_argument("--episodes", type=int, default=300, help="LiDAR: scripted episodes to clone")
    parser.add_argument("--steps", type=int, default=3000, help="LiDAR: Adam steps of the clone")
    parser.add_argument("--runs", type=Path, help="the sweep's results of the readings (default: the row's folder)")
    parser.add_argument("--remeasure", action="store_true", help="measure the levels and gates again (default: kept "
                        "from the row's json where its reading and --episodes/--steps are the same)")  # fmt: skip
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    RESULTS.mkdir(parents=True, exist_ok=True)
    for row in args.rows:
        runs = (args.runs or SWEEPS / CALIBRATED[row].runs).resolve()
        runs = runs.relative_to(REPOSITORY) if runs.is_relative_to(REPOSITORY) else runs  # no machine paths in files
        # every reading's score, measured here or not: the best of them rules readings out
        scores = {reading: score(row, reading, REPOSITORY / runs) for reading in READINGS[row]}
        best = min((scored[0] for scored in scores.values() if scored[0] is not None), default=np.inf)
        kept = {} if args.remeasure else kept_measurements(row, args)
        measured = {}
        for reading, kwargs in READINGS[row].items():
            if args.readings and reading not in args.readings:
                continue
            value, bound, cells, seeds = scores[reading]
            no_rl = kept.get(reading) or {"levels": levels(row, kwargs), "gate": gate(row, kwargs, args)}
            do_nothing = {f"{name}_score": level_score(row, no_rl["levels"][name]) for name in ("stay", "random")}
            measured[reading] = {"kwargs": kwargs, "env": resolved_env(row, kwargs), **no_rl, "cells": cells,
                                 "seeds": seeds, "score": value, "bound": bound, **do_nothing,
                                 "added": ADDED.get(row, {}).get(reading), "runs_of": source_of(row, reading)}  # fmt: skip
            print(f"{row} {reading}: {measured[reading]}", flush=True)
        text = "\n".join([
            f"# Calibration of the {row} row on the paper's baseline columns", "",
            f"Generated by `python reproduction/benchmarks/calibration.py --rows {row} "
            f"--episodes {args.episodes} --steps {args.steps}`"
            f" (levels: 100 episodes from reset seed {CURVE_SEED}); the RL cells are the means over the seeds of "
            f"`reproduction/benchmarks/sweep.py` runs under `{runs}`, score as this script's docstring fixes it; stay's "
            "and random's scores: the same score with those levels in place of every scored column's figures.", "",
            versions_line(), "", table(row, measured, best), ""])  # fmt: skip
        (RESULTS / f"{row}.md").write_text(text)
        (RESULTS / f"{row}.json").write_text(json.dumps({"args": {**vars(args), "runs": str(runs)},
                                                         "readings": measured}, indent=1) + "\n")  # fmt: skip
        print(text, flush=True)


if __name__ == "__main__":
    main()
