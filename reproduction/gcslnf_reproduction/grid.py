"""The grid: every (algorithm, row, seed) run as one Ray task. Without an address Ray starts embedded on this
machine with one worker per core (and a watchdog that stops its processes if the driver is killed); with one
(``--address`` or ``RAY_ADDRESS``) the same command runs on an existing cluster, whose nodes need this package
installed (or a ``runtime_env`` that ships it) and the results folder on a shared file system.

Each run's warnings (a damaged checkpoint moved aside, one of another configuration removed, the step it resumes
from) come back with its result and are printed with its name; a run that raises, or whose worker dies twice (it
is retried once), is reported as failed, named, and the others go on."""

from __future__ import annotations

import importlib
import os
import socket
import sys
import traceback
import warnings
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from gcslnf_reproduction.files import RunLocked, remove_stale_locks
from gcslnf_reproduction.identity import configuration, configuration_hash
from gcslnf_reproduction.runs import finished_result, run
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.checkpoints import checkpoint_steps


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
    finished: run name -> "missing", "damaged: ..." (moved aside) or "stale: <what changed>", followed by
    "; its newest checkpoint is at N steps" where it has checkpoints to resume from."""
    todo, notes = [], {}
    for spec in specs:
        _, status = finished_result(spec, results, configuration_hash(configuration(spec)))
        if status != "finished":
            todo.append(spec)
            steps = checkpoint_steps(spec.checkpoint_folder(results))
            notes[spec.name] = status + (f"; its newest checkpoint is at {steps[0]} steps (resumed if whole)" if steps else "")
    return todo, notes


def require(module: str) -> Any:
    """Import ``module`` (Ray), where the tests put a stand-in."""
    return importlib.import_module(module)


ADDRESS_TIMEOUT = 5.0  # seconds a cluster's address has to answer


def check_address(address: str, timeout: float = ADDRESS_TIMEOUT) -> None:
    """Raise a ConnectionError naming ``address`` unless a TCP connection to it opens within ``timeout`` seconds
    (Ray itself retries an address that does not answer for minutes); "auto" and "local" are Ray's to resolve."""
    if address in ("auto", "local"):
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise ConnectionError(f"the Ray address {address!r} is not host:port (nor ray://host:port, auto or local)")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as error:
        raise ConnectionError(f"no Ray cluster answers at {address} ({error}); start one there (ray start --head) or "
                              "leave --address and RAY_ADDRESS out to run Ray on this machine") from None  # fmt: skip


RAY_START_TRIES = 3  # a fully loaded machine can keep Ray's node from registering in the 30 s Ray allows it
RAY_START_TIMEOUT = "timed out during startup"


def start_ray(address: str | None) -> Any:
    """Join the cluster at ``address`` (or ``RAY_ADDRESS``), or start Ray here with one worker per usable core and
    a watchdog; returns the watchdog process (None on a cluster)."""
    from gcslnf_reproduction import ray_watchdog

    ray = require("ray")
    address = address or os.environ.get("RAY_ADDRESS")
    if address:
        check_address(address)
        ray.init(address=address)
        return None
    watchdog = ray_watchdog.start_watchdog()  # before Ray starts: a driver killed while Ray starts leaves nothing either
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


Task = Callable[[RunSpec, Path], dict[str, Any]]


def with_warnings(task: Task, spec: RunSpec, results: Path) -> tuple[dict[str, Any], list[str], str]:
    """``task(spec, results)`` in a Ray worker: its result (``{"failed": why}`` where it raised), the warnings it
    issued (each once, as "Category: message") and the traceback of its error ("" without one)."""
    error = ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = task(spec, results)
        except Exception as raised:  # the run fails, named; the grid goes on
            result, error = {"failed": f"{type(raised).__name__}: {raised}"}, traceback.format_exc()
    said = [f"{warning.category.__name__}: {warning.message}" for warning in caught]
    return result, list(dict.fromkeys(said)), error


def _collected(ray: Any, done: Any, spec: RunSpec) -> dict[str, Any]:
    """The result of the finished task ``done``, its warnings and its error printed (to stderr) with the run's
    name; ``{"failed": why}`` for a run that raised or whose worker died on both tries."""
    try:
        result, said, error = ray.get(done)
    except ray.exceptions.RayError as raised:
        crashed = isinstance(raised, (ray.exceptions.WorkerCrashedError, ray.exceptions.OutOfMemoryError))
        died = f"its Ray worker died on both tries ({type(raised).__name__})"
        why = died if crashed else f"{type(raised).__name__}: {raised}"
        result, said, error = {"failed": why}, [], ""
    for line in said:
        print(f"{spec.name}: {line}", file=sys.stderr, flush=True)
    if error:
        print(f"{spec.name} failed:\n{error}", file=sys.stderr, flush=True)
    return result


def run_on_ray(
    specs: list[RunSpec], results: Path, address: str | None = None, task: Task = run_or_skip
) -> Iterator[tuple[RunSpec, dict]]:
    """Run ``task`` (``run_or_skip``) on each of ``specs`` as a Ray task of one CPU; yield each (spec, result) as it
    finishes: a result ``{"skipped": why}`` for a run that another process is running, ``{"failed": why}`` for one
    that raised or whose worker died twice (a dead worker's task is retried once). Each run's warnings are printed
    with its name as it finishes; the lock files of runs whose process is gone are removed before and after."""
    ray = require("ray")
    results = results.resolve()
    remove_stale_locks(results / ".locks")
    watchdog = start_ray(address)
    remote_run = ray.remote(num_cpus=1, max_retries=1, retry_exceptions=False)(with_warnings)
    try:
        waiting = {remote_run.remote(task, spec, results): spec for spec in specs}
        while waiting:
            (done,), _ = ray.wait(list(waiting), num_returns=1)
            spec = waiting.pop(done)
            yield spec, _collected(ray, done, spec)
    finally:
        ray.shutdown()
        if watchdog is not None:
            watchdog.terminate()
        remove_stale_locks(results / ".locks")
