"""Measured sweeps of what the paper leaves open, on the experiment harness (resumable, one Ray task per run).

Each named variant is a set of constructor arguments of one algorithm; every (variant, row, seed) is a run
of ``sb3_gcslnf.experiments`` (the row's budget, a curve with the training instruments every 2,500 steps,
100 greedy final episodes), written under ``--results``. The script then prints and writes a table of
the final distance per variant and row (mean ± std over seeds), the paper's figure beside it, to
``<results>/<algo>__<rows>__<variants>.md``.

    python benchmarks/sweep.py --algo gcslnf --rows four_room obstacle --seeds 0 1 2 [--variants default batch512]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from speed import TARGETS
from stable_baselines3.common.noise import NormalActionNoise

from sb3_gcslnf.experiments.curves import Results, plot_curves
from sb3_gcslnf.experiments.grid import pending, run_on_ray
from sb3_gcslnf.experiments.readings import READINGS
from sb3_gcslnf.experiments.report import METRIC_NAMES, load_results
from sb3_gcslnf.experiments.spec import RunSpec
from sb3_gcslnf.experiments.tables import ROWS

RESULTS = Path(__file__).parent / "results" / "sweeps"
CRL_TUNED = {"learning_rate": 3e-4, "future_discount": 0.9, "train_freq": 4, "gradient_steps": 1}
ENV = "env"  # a variant's key for the env's keyword arguments (an env reading), beside the constructor arguments
# algorithm -> variant -> constructor arguments (and under "env" the env's); "default" is the package's defaults
VARIANTS: dict[str, dict[str, dict]] = {
    "gcslnf": {
        "default": {},
        "batch512": {"batch_size": 512},  # Q: 256 hindsight + 256 original-goal rows; p_phi: 170 x 3 pairs
        "threshold2": {"distance_kwargs": {"threshold": 2}},  # Fetch: 5 steps of up to 5 cm span 5x its 5 cm success radius
        "threshold10": {"distance_kwargs": {"threshold": 10}},
        "threshold15": {"distance_kwargs": {"threshold": 15}},
        "threshold25": {"distance_kwargs": {"threshold": 25}},
        "gamma099": {"gamma": 0.99},
        # the greedy action shares collapse (an action greedy on 1-2% of probes for a whole run): does the
        # regularisation of eq. 2, which pushes every action down on every hindsight row, keep it there?
        "alpha005": {"alpha": 0.05},
        "alpha0": {"alpha": 0.0},
        # issue 12: the compute a step costs (the default: one update per 4 env steps)
        "every_step": {"train_freq": 1, "gradient_steps": -1},  # the default before the train_freq sweep
        "train_freq2": {"train_freq": 2, "gradient_steps": 1},
        "train_freq4": {"train_freq": 4, "gradient_steps": 1},
        "train_freq8": {"train_freq": 8, "gradient_steps": 1},
        "batch128": {"batch_size": 128},
        "distance_every2": {"distance_interval": 2},  # p_phi costs about as much as Q per step
        # issue 11: the batch split and the hindsight offset, which the paper leaves open
        "original25": {"original_batch_fraction": 0.25},
        "original75": {"original_batch_fraction": 0.75},
        # hindsight goals i - t uniform (the default before sweeps/gcslnf_uniform_offsets; now 0.9^(i-t-1))
        "uniform": {"future_discount": None},
        "geometric09": {"future_discount": 0.9},  # the Discrete default, on the Box rows
        "geometric095": {"future_discount": 0.95},  # the cars: between 0.9 (four-room's choice) and uniform (parking's)
        "pairs768": {"distance_kwargs": {"pairs_per_step": 768}},  # p_phi: 256 anchors x 3 pairs per step
        "near_weight2": {"distance_kwargs": {"term_weights": (2.0, 1.0, 1.0)}},  # eq. 9's D+ term counts twice
    },
    "her_a2c": {  # issue 13; the first sweep, from eq. 15 as written, is in sweeps/her_a2c_eq15
        "default": {},  # importance ratios truncated at 1
        "eq15": {"importance_clip": None},  # eq. 15 as written: the softmax collapses
        "entropy001": {"ent_coef": 0.01},
        "normalized": {"normalize_advantage": True},
    },
    "her_ddpg": {  # Fetch Reach: the greedy actor saturates at a corner of [-1, 1]^4 by 2.5k steps (0.94-1.25 away)
        "default": {},
        "gamma098": {"gamma": 0.98},  # 1 - 1/T, the original HER's discount
        "start1k": {"learning_starts": 1_000},  # uniform random actions for 20 episodes before the first update
        "start5k": {"learning_starts": 5_000},
        "lr3e4": {"learning_rate": 3e-4},
        "relu256": {"policy_kwargs": {"net_arch": [256, 256, 256]}},  # the original HER's network (ReLU, SB3's default)
        "relu256_start1k": {"policy_kwargs": {"net_arch": [256, 256, 256]}, "learning_starts": 1_000},
    },
    "gcsl": {
        "default": {},  # hindsight offsets uniform
        "geometric09": {"future_discount": 0.9},  # hindsight goals nearer, as GCSL-NF's Discrete default
    },
    "her_dqn": {"default": {}},  # the paper's HER DQN; the calibration runs it on the env readings
    "wgcsl": {  # appendix A states the exception "except Point Mass Navigation with Initial Bias" for GCSL only
        "default": {},  # 200 random trajectories first, in every row (appendix A's W-GCSL paragraph)
        "no_random_start": {"random_episodes": 0},  # GCSL's exception on the initial-bias row applied to W-GCSL too
    },
    "crl": {  # issue 13: what the paper's appendix A leaves open; the first sweep is in sweeps/crl_lr1e3_uniform
        "default": {},  # Adam 3e-4, goals weighted 0.5^(k-1); the other variants were run from Adam 1e-3, uniform goals
        "repr16": {"policy_kwargs": {"representation_dim": 16}},
        "repr256": {"policy_kwargs": {"representation_dim": 256}},
        "lr3e4": {"learning_rate": 3e-4},
        "logsumexp001": {"logsumexp_coef": 0.01},
        "random_start": {"learning_starts": 10_000},  # 200 random trajectories first, as GCSL and W-GCSL (appendix A)
        "geometric099": {"future_discount": 0.99},  # goals k steps ahead with weight 0.99^k, as the original CRL
        "geometric09": {"future_discount": 0.9},  # the same, mean 10 steps ahead: a more local critic
        "train_freq4": {"train_freq": 4, "gradient_steps": 1},  # GCSL-NF's update rate
        "softmax1": {"policy_kwargs": {"sampling_temperature": 1.0}},  # collect with a ~ softmax(f(s, ., g))
        # the greedy action flips between evaluations (curves jump by 0.05-0.1): slower and more local critics
        "lr1e4": {"learning_rate": 1e-4},
        "lr3e4_geometric09": {"learning_rate": 3e-4, "future_discount": 0.9},
        "lr3e4_geometric05": {"learning_rate": 3e-4, "future_discount": 0.5},
        "geometric05": {"future_discount": 0.5},
        # the three best single changes together, without and with softmax collection
        "tuned": CRL_TUNED,
        "tuned_softmax1": {**CRL_TUNED, "policy_kwargs": {"sampling_temperature": 1.0}},
    },
}


# variants run only when named (--variants): section 6 of the paper (issue 14), env readings
BRAKE_STOP = {ENV: {"brake": "stop"}}  # the cars: the brake slows the car towards rest (the paper's "braking force")
# observations and goals scaled by their running mean and std (clipped), for the policy and for p_phi
NORMALIZED = {"policy_kwargs": {"normalize_inputs": True}, "distance_kwargs": {"normalize_inputs": True}}
NAMED_ONLY: dict[str, dict[str, dict]] = {
    "gcsl": {
        "brake_stop": BRAKE_STOP,
        "brake_stop_geometric09": {**BRAKE_STOP, "future_discount": 0.9},
    },
    "her_ddpg": {"brake_stop": BRAKE_STOP},
    "gcslnf": {
        "brake_stop": BRAKE_STOP,
        "brake_stop_geometric09": {**BRAKE_STOP, "future_discount": 0.9},
        "positive_only": {"beta_original": 0.0},  # figure 7: relabelled goals only
        "original_only": {"beta_plus": 0.0},  # figure 7: original goals only
        "simclr_tt": {"distance_class": "simclr_tt"},  # figures 8, 9
        "successor": {"distance_class": "successor"},
        # issue 11: the continuous variant's open choices (Box rows only: car point mass, car four-room)
        "delay2": {"policy_delay": 2},
        "tau005": {"tau": 0.005},
        "negatives4": {"policy_kwargs": {"random_negatives": 4}},
        "action_l2": {"policy_kwargs": {"action_l2": 1.0}},  # the original HER's weight: keeps the actor's tanh off its bounds
        "noise01": {"action_noise": NormalActionNoise(np.zeros(4), np.full(4, 0.1))},  # the cars' 4-D actions (gas, brake)
        # the actor's saturation on Fetch: inputs scaled, the tanh pulled off its bounds, or no tanh
        "normalized": NORMALIZED,
        "pre_tanh_l2": {"policy_kwargs": {"pre_tanh_l2": 0.01}},  # 0.01 u^2 = 0.25 at the |u| = 5 of a saturated actor
        "clip": {"policy_kwargs": {"actor_bound": "clip"}},
        "normalized_pre_tanh_l2": {**NORMALIZED, "policy_kwargs": {"normalize_inputs": True, "pre_tanh_l2": 0.01}},
    },
}


def settings(algo: str) -> dict[str, dict]:
    """Every variant of ``algo``: the sweep's, those run only when named, and every env reading of the calibration
    (``sb3_gcslnf.experiments.readings``) by its name."""
    readings = {name: {ENV: kwargs} for row in READINGS.values() for name, kwargs in row.items() if name != "default"}
    return {**readings, **VARIANTS.get(algo, {}), **NAMED_ONLY.get(algo, {})}


def specs(
    algo: str, variants: list[str], rows: list[str], seeds: list[int], steps: int | None, keep_models: bool = False
) -> list[RunSpec]:
    return [
        RunSpec(
            algo,
            row,
            seed,
            steps or ROWS[row].steps,
            variant="" if name == "default" else name,
            overrides=tuple((key, value) for key, value in settings(algo)[name].items() if key != ENV),
            keep_model=keep_models,
            env_overrides=tuple(settings(algo)[name].get(ENV, {}).items()),
        )
        for row in rows
        for name in variants
        for seed in seeds
    ]


def label_of(algo: str, variant: str) -> str:
    """The run label of a variant: ``gcslnf`` for the defaults, ``gcslnf-batch512`` otherwise."""
    return algo if variant == "default" else f"{algo}-{variant}"


def table(algo: str, variants: list[str], rows: list[str], loaded: Results) -> str:
    """Final distances per variant and row; a row of several metrics (LiDAR, pusher, cars) shows each, split by /."""
    headers = [f"{row} ({' / '.join(METRIC_NAMES[metric] for metric in ROWS[row].metrics)})" for row in rows]
    lines = ["| variant | settings | " + " | ".join(headers) + " |", "|---|---|" + "---|" * len(rows)]
    for name in variants:
        label = label_of(algo, name)
        cells = []
        for row in rows:
            runs = loaded.get((row, label), [])
            values = [np.array([result["final"][metric] for result in runs]) for metric in ROWS[row].metrics]
            cells.append(
                " / ".join(f"{v.mean():.3f} ± {v.std():.3f}" for v in values) + f" ({len(runs)})" if runs else "missing"
            )
        lines.append(f"| {name} | `{settings(algo)[name] or 'defaults'}` | " + " | ".join(cells) + " |")
    paper = [" / ".join(f"{ROWS[row].paper[metric][algo].mean:.3f} ± {ROWS[row].paper[metric][algo].std:.3f}"
                        for metric in ROWS[row].metrics) for row in rows]  # fmt: skip
    lines.append("| paper | | " + " | ".join(paper) + " |")
    return "\n".join(lines)


def reached(result: dict, metric: str, target: float) -> tuple[int, float] | None:
    """Env steps and training seconds at the first curve point whose ``metric`` is <= ``target`` (runs older
    than the curve's clock: the steps at the run's mean steps/s)."""
    point = next((point for point in result["curve"] if point[metric] <= target), None)
    if point is None:
        return None
    return point["steps"], point.get("learn_seconds", point["steps"] / result["steps_per_second"])


def time_to_target_table(algo: str, variants: list[str], rows: list[str], loaded: Results) -> str:
    """Mean env steps and training seconds to the row's target of ``speed.py`` (over the seeds that reach it)."""
    rows = [row for row in rows if ROWS[row].env_id in TARGETS]
    if not rows:
        return ""
    lines = ["| variant | " + " | ".join(f"{row} (<= {TARGETS[ROWS[row].env_id]})" for row in rows) + " |",
             "|---|" + "---|" * len(rows)]  # fmt: skip
    for name in variants:
        runs = {row: loaded.get((row, label_of(algo, name)), []) for row in rows}
        cells = []
        for row, row_runs in runs.items():
            times = [reached(result, ROWS[row].metrics[0], TARGETS[ROWS[row].env_id]) for result in row_runs]
            times = np.array([time for time in times if time is not None]).reshape(-1, 2)  # (steps, seconds) rows
            if len(times):
                steps, seconds = times.mean(axis=0)
                cells.append(f"{steps:.0f} steps, {seconds:.0f} s ({len(times)}/{len(row_runs)} reached)")
            else:
                cells.append(f"not reached (0/{len(row_runs)})")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n\nTime to target (first curve point at or below it; training seconds exclude evaluation):\n\n" + "\n".join(lines)


def windowed_curve_table(algo: str, variants: list[str], rows: list[str], loaded: Results, window: int = 10_000) -> str:
    """Where each curve flattens: the row's first metric at the curve's evaluations, mean over seeds and over
    each ``window`` env steps."""
    cells: dict[tuple[str, str], dict[int, float]] = {}
    for name in variants:
        for row in rows:
            runs = loaded.get((row, label_of(algo, name)), [])
            points = np.array([(point["steps"], point[ROWS[row].metrics[0]]) for run in runs for point in run["curve"]])
            if len(points):
                window_ends = np.ceil(points[:, 0] / window).astype(int) * window  # window (end - window, end]
                cells[name, row] = {end: points[window_ends == end, 1].mean() for end in np.unique(window_ends)}
    if not cells:
        return ""
    ends = sorted({end for means in cells.values() for end in means})
    lines = ["| variant | row | " + " | ".join(f"{end // 1000}k" for end in ends) + " |", "|---|---|" + "---|" * len(ends)]
    for (name, row), means in cells.items():
        lines.append(f"| {name} | {row} | " + " | ".join(f"{means[end]:.3f}" if end in means else "" for end in ends) + " |")
    return (f"\n\nThe curves by {window // 1000}k env steps (first metric; mean over seeds and over the evaluations of "
            f"each window, {window // 1000}k = the window ending there):\n\n" + "\n".join(lines))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="gcslnf", choices=list(VARIANTS))
    parser.add_argument("--variants", nargs="+")
    parser.add_argument("--rows", nargs="+", default=["four_room", "obstacle"], choices=list(ROWS))
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--steps", type=int, help="default: each row's budget")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--address")
    parser.add_argument("--keep-models", action="store_true", help="save each trained model beside its result file")
    args = parser.parse_args()
    variants = args.variants or list(VARIANTS[args.algo])
    results = args.results / args.algo
    todo, notes = pending(specs(args.algo, variants, args.rows, args.seeds, args.steps, args.keep_models), results)
    for name, status in notes.items():
        print(f"{name}: {status}", flush=True)
    print(f"{len(todo)} runs to go", flush=True)
    for spec, result in run_on_ray(todo, results, args.address) if todo else []:
        print(f"{spec.name}: {result.get('final', result)}", flush=True)
    loaded = load_results(results)
    text = f"# Sweep of {args.algo} ({Path(__file__).name})\n\nFinal distance of each metric of the row, " \
           f"mean ± std over seeds (number of runs).\n\n" + table(args.algo, variants, args.rows, loaded) \
        + time_to_target_table(args.algo, variants, args.rows, loaded) \
        + windowed_curve_table(args.algo, variants, args.rows, loaded) + "\n"  # fmt: skip
    stem = f"{args.algo}__{'_'.join(args.rows)}__{'_'.join(variants)}"
    labels = {label_of(args.algo, name): name for name in variants}
    for row in args.rows:
        metrics = {metric: METRIC_NAMES[metric] for metric in ROWS[row].metrics}
        if plot_curves(loaded, row, labels, metrics, args.results / f"{stem}__{row}.png"):
            text += f"\n![{row}]({stem}__{row}.png)\n"
    print(text)
    (args.results / f"{stem}.md").write_text(text)


if __name__ == "__main__":
    main()
