"""The grid: every (algorithm, row, seed) run as one Ray task. Without an address Ray starts embedded on this
machine with one worker per core; with one (``--address`` or ``RAY_ADDRESS``) the same command runs on an
existing cluster, whose nodes need this package installed (or a ``runtime_env`` that ships it)."""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from sb3_gcslnf.experiments.runs import RunSpec, run
from sb3_gcslnf.experiments.tables import ROWS


def grid(
    algos: Iterable[str] | None, rows: Iterable[str], seeds: Iterable[int], steps: int | None, **spec: Any
) -> list[RunSpec]:
    """The runs of ``rows`` x their algorithms (only those of ``algos`` when given) x ``seeds``; ``steps`` None
    takes each row's budget. ``spec`` holds the other ``RunSpec`` fields (eval_freq, ...)."""
    chosen = None if algos is None else set(algos)
    return [
        RunSpec(algo, row, seed, steps or ROWS[row].steps, **spec)
        for row in rows
        for algo in ROWS[row].all_algorithms
        if chosen is None or algo in chosen
        for seed in seeds
    ]


def pending(specs: Iterable[RunSpec], results: Path) -> list[RunSpec]:
    """The runs without a result file: a finished run is never repeated."""
    return [spec for spec in specs if not spec.result_file(results).exists()]


def start_ray(address: str | None) -> None:
    """Join the cluster at ``address`` (or ``RAY_ADDRESS``), or start Ray here with one worker per core."""
    import ray

    address = address or os.environ.get("RAY_ADDRESS")
    if address:
        ray.init(address=address)
    else:
        ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)


def run_on_ray(specs: list[RunSpec], results: Path, address: str | None = None) -> Iterator[tuple[RunSpec, dict]]:
    """Run ``specs`` as Ray tasks of one CPU each; yield each (spec, result) as it finishes."""
    import ray

    start_ray(address)
    remote_run = ray.remote(num_cpus=1, max_retries=0)(run)
    try:
        waiting = {remote_run.remote(spec, results.resolve()): spec for spec in specs}
        while waiting:
            (done,), _ = ray.wait(list(waiting), num_returns=1)
            spec = waiting.pop(done)
            yield spec, ray.get(done)
    finally:
        ray.shutdown()
