"""The grid: every (algorithm, row, seed) run as one Ray task. Without an address Ray starts embedded on this
machine with one worker per core (and a watchdog that stops its processes if the driver is killed); with one
(``--address`` or ``RAY_ADDRESS``) the same command runs on an existing cluster, whose nodes need this package
installed (or a ``runtime_env`` that ships it) and the results folder on a shared file system."""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from gcslnf_reproduction.files import RunLocked
from gcslnf_reproduction.identity import configuration, configuration_hash
from gcslnf_reproduction.runs import finished_result, run
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS


def _unique(values: Iterable[Any]) -> list[Any]:
    """``values`` without repeats, in their first order."""
    return list(dict.fromkeys(values))


def grid(
    algos: Iterable[str] | None, rows: Iterable[str], seeds: Iterable[int], steps: int | None, **spec: Any
) -> list[RunSpec]:
    """The runs of ``rows`` x their algorithms (only those of ``algos`` when given) x ``seeds``, each once;
    ``steps`` None takes each row's budget. ``spec`` holds the other ``RunSpec`` fields (eval_freq, ...).
    A choice that leaves no run raises a ValueError saying which algorithm has no column in which row."""
    rows, seeds = _unique(rows), _unique(seeds)
    chosen = None if algos is None else _unique(algos)
    specs = [
        RunSpec(algo, row, seed, ROWS[row].steps if steps is None else steps, **spec)
        for row in rows
        for algo in ROWS[row].all_algorithms
        if chosen is None or algo in chosen
        for seed in seeds
    ]
    if not specs:
        raise ValueError(f"no runs: {'; '.join(absent_columns(chosen or [], rows))}" if chosen else "no runs: no rows")
    return specs


def absent_columns(algos: Iterable[str], rows: Iterable[str]) -> list[str]:
    """For each algorithm that has no column in some of ``rows``: which rows, and why (its action spaces)."""
    notes = []
    for algo in algos:
        missing = [row for row in rows if algo not in ROWS[row].all_algorithms]
        if missing:
            acts = " or ".join(space.__name__ for space in ALGORITHMS[algo].action_spaces)
            notes.append(f"{algo} ({acts} actions) has no column in {', '.join(missing)}")
    return notes


def pending(specs: Iterable[RunSpec], results: Path) -> tuple[list[RunSpec], dict[str, str]]:
    """The runs without a finished result of their current configuration, and a word on each that is not
    finished: run name -> "missing", "damaged: ..." (moved aside) or "stale: <what changed>"."""
    todo, notes = [], {}
    for spec in specs:
        _, status = finished_result(spec, results, configuration_hash(configuration(spec)))
        if status != "finished":
            todo.append(spec)
            notes[spec.name] = status
    return todo, notes


RAY_START_TRIES = 3  # a fully loaded machine can keep Ray's node from registering in the 30 s Ray allows it
RAY_START_TIMEOUT = "timed out during startup"


def start_ray(address: str | None) -> Any:
    """Join the cluster at ``address`` (or ``RAY_ADDRESS``), or start Ray here with one worker per usable core and
    a watchdog; returns the watchdog process (None on a cluster)."""
    import ray

    from gcslnf_reproduction.ray_watchdog import start_watchdog

    address = address or os.environ.get("RAY_ADDRESS")
    if address:
        ray.init(address=address)
        return None
    watchdog = start_watchdog()  # before Ray starts: a driver killed while Ray starts leaves nothing either
    for attempt in range(1, RAY_START_TRIES):
        try:
            _start_local_ray(ray)
            return watchdog
        except Exception as error:  # Ray raises a bare Exception when its node misses the 30 s to register
            if RAY_START_TIMEOUT not in str(error):
                raise
            ray.shutdown()
            print(f"Ray did not start ({error}); try {attempt + 1} of {RAY_START_TRIES}", flush=True)
    _start_local_ray(ray)
    return watchdog


def _start_local_ray(ray: Any) -> None:
    # "local": a new instance of its own, even where a cluster started by `ray start` runs on this machine
    ray.init(address="local", num_cpus=usable_cores(), include_dashboard=False, log_to_driver=False)


def usable_cores() -> int:
    """The cores this process may run on (``taskset`` and container limits count), one Ray worker each."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def run_or_skip(spec: RunSpec, results: Path) -> dict[str, Any]:
    """``run``, or ``{"skipped": why}`` when another live process holds the run's lock."""
    try:
        return run(spec, results)
    except RunLocked as locked:
        return {"skipped": str(locked)}


def run_on_ray(specs: list[RunSpec], results: Path, address: str | None = None) -> Iterator[tuple[RunSpec, dict]]:
    """Run ``specs`` as Ray tasks of one CPU each; yield each (spec, result) as it finishes (a result
    ``{"skipped": why}`` for a run that another process is running)."""
    import ray

    watchdog = start_ray(address)
    remote_run = ray.remote(num_cpus=1, max_retries=0)(run_or_skip)
    try:
        waiting = {remote_run.remote(spec, results.resolve()): spec for spec in specs}
        while waiting:
            (done,), _ = ray.wait(list(waiting), num_returns=1)
            spec = waiting.pop(done)
            yield spec, ray.get(done)
    finally:
        ray.shutdown()
        if watchdog is not None:
            watchdog.terminate()
