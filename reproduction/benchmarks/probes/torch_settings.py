"""GCSL-NF's env steps/s on point mass with and without ``configure_torch_for_small_networks``.

Building a model leaves torch's process-wide settings alone; this measures what the explicit
settings are worth. Each setting runs in its own fresh process (the settings are process-wide),
one after the other, on the same seed: torch's defaults, one thread only, denormals flushed only,
and both (what ``configure_torch_for_small_networks(1)`` sets). Steps/s is reported per window
of ``--window`` env steps, because denormals appear only once the logistic outputs saturate. ``--concurrent N``
runs N processes of each setting at once (seeds ``--seed`` and up), as the grid and the sweeps share a machine's
cores, and reports their mean steps/s per window.

    python reproduction/benchmarks/probes/torch_settings.py [--steps 30000] [--window 5000] [--seed 0] [--concurrent 1]

Prints a markdown table and writes it, with the raw numbers, to reproduction/benchmarks/results/torch_settings.{md,json}
(``torch_settings_concurrent<N>`` for N > 1).
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import time
from multiprocessing import get_context
from pathlib import Path

from gcslnf_reproduction.instruments.versions import versions_line
from sb3_gcslnf import GCSLNF

RESULTS = Path(__file__).parents[1] / "results" / "torch_settings"
TRAIN_FREQ = inspect.signature(GCSLNF).parameters["train_freq"].default
SETTINGS = {
    "torch defaults": dict(threads=None, flush_denormal=False),
    "1 thread": dict(threads=1, flush_denormal=False),
    "denormals flushed": dict(threads=None, flush_denormal=True),
    "both (configure_torch_for_small_networks)": dict(threads=1, flush_denormal=True),
}


def run(job: tuple[str, int, int, int]) -> dict:
    name, steps, window, seed = job
    import gymnasium as gym
    import torch as th

    setting = SETTINGS[name]
    if setting["threads"] is not None:
        th.set_num_threads(setting["threads"])
    th.set_flush_denormal(setting["flush_denormal"])
    model = GCSLNF("MultiInputPolicy", gym.make("sb3_gcslnf/PointMass-v0"), seed=seed)
    windows = []
    while model.num_timesteps < steps:
        start = time.perf_counter()
        model.learn(window, reset_num_timesteps=False)
        windows.append(window / (time.perf_counter() - start))
    return {"setting": name, "threads": th.get_num_threads(), "steps_per_second": windows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--window", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--concurrent", type=int, default=1, help="processes of each setting at once")
    args = parser.parse_args()

    runs = []
    for name in SETTINGS:  # fresh processes for each setting, one setting after the other
        jobs = [(name, args.steps, args.window, args.seed + offset) for offset in range(args.concurrent)]
        with get_context("spawn").Pool(args.concurrent) as pool:
            together = pool.map(run, jobs)
        mean = [sum(values) / len(values) for values in zip(*(result["steps_per_second"] for result in together), strict=True)]
        runs.append({**together[0], "steps_per_second": mean, "each": [result["steps_per_second"] for result in together]})
        print(f"{name}: {[round(s) for s in runs[-1]['steps_per_second']]} steps/s", flush=True)
    windows = [f"{(i + 1) * args.window / 1000:g}k" for i in range(len(runs[0]["steps_per_second"]))]
    lines = [
        f"# GCSL-NF env steps/s by torch setting ({Path(__file__).name})",
        "",
        f"Point mass, seed {args.seed}, defaults of GCSLNF (batch 256, train_freq {TRAIN_FREQ}), steps/s over each "
        f"window of {args.window} env steps"
        + (f", the mean of {args.concurrent} processes of each setting run at once" if args.concurrent > 1 else "")
        + f"; {versions_line()}, {os.cpu_count()} cores.",
        "",
        "| setting | torch threads | " + " | ".join(f"steps/s to {w}" for w in windows) + " |",
        "|---|---|" + "---|" * len(windows),
    ]
    for result in runs:
        cells = " | ".join(f"{s:.0f}" for s in result["steps_per_second"])
        lines.append(f"| {result['setting']} | {result['threads']} | {cells} |")
    text = "\n".join(lines) + "\n"
    print(text)
    out = RESULTS if args.concurrent == 1 else RESULTS.with_name(f"{RESULTS.name}_concurrent{args.concurrent}")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".md").write_text(text)
    out.with_suffix(".json").write_text(json.dumps({"args": vars(args), "runs": runs}, indent=2))


if __name__ == "__main__":
    main()
