"""Reading a results folder: one configuration per (row, column) cell, never a mix, and which are stale."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.files import DamagedResult, load_result
from gcslnf_reproduction.identity import (
    cell_hash,
    configuration_hash,
    current_configuration,
)


@dataclass
class Loaded:
    """The result files of a folder: one configuration per (row, label) cell (``shown``), the other configurations
    found for a cell (``others``: (row, label) -> hash -> runs), the hashes that are not the current code's
    (``stale``) and the files that could not be read (``unread``: file -> why)."""

    shown: Results
    others: dict[tuple[str, str], dict[str, list[dict]]] = field(default_factory=dict)
    stale: set[str] = field(default_factory=set)
    unread: dict[str, str] = field(default_factory=dict)


def run_label(configuration: dict) -> str:
    variant = configuration.get("variant", "")
    return f"{configuration['algo']}-{variant}" if variant else configuration["algo"]


def _is_current(run: dict) -> bool:
    current = current_configuration(run["configuration"])
    return current is not None and configuration_hash(current) == run.get("configuration_hash")


def load_grid(results: Path) -> Loaded:
    """Every result file under ``results`` (checkpoints aside), grouped by row and label (the algorithm with its
    variant: ``gcslnf-batch512``) and configuration hash; each cell shows one configuration, never a mix: the
    current code's if it has runs, else the one with the most runs (then the lowest hash). Runs sorted by seed."""
    cells: dict[tuple[str, str], dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    loaded = Loaded(shown={})
    for path in sorted(results.glob("*/*.json")):
        try:
            result = load_result(path)
        except DamagedResult as error:
            loaded.unread[str(path)] = str(error)
            continue
        configuration_ = result["configuration"]
        digest = cell_hash(configuration_) if "configuration_hash" in result else "format 1"
        cells[configuration_["row"], run_label(configuration_)][digest].append(result)
    for cell, by_hash in cells.items():
        current = {digest for digest, runs in by_hash.items() if all(_is_current(run) for run in runs)}
        loaded.stale |= set(by_hash) - current
        shown = min(by_hash, key=lambda digest: (digest not in current, -len(by_hash[digest]), digest))
        loaded.shown[cell] = sorted(by_hash.pop(shown), key=lambda result: result["configuration"]["seed"])
        if by_hash:
            loaded.others[cell] = dict(by_hash)
    return loaded


def load_results(results: Path) -> Results:
    """``load_grid(results).shown``: one configuration per (row, label), runs sorted by seed."""
    return load_grid(results).shown


def finals(results: Results, row: str, algo: str, metric: str) -> np.ndarray:
    """The final value of ``metric`` of each seed of (row, algo)."""
    return np.array([result["final"][metric] for result in results.get((row, algo), [])])


def hash_of(results: Results, row: str, algo: str) -> str:
    """The cell hash of (row, algo)'s configuration ("format 1" without one), "" without runs."""
    runs = results.get((row, algo), [])
    if not runs:
        return ""
    return cell_hash(runs[0]["configuration"]) if "configuration_hash" in runs[0] else "format 1"


def stale_mark(results: Results, row: str, algo: str, stale: set[str] | None) -> str:
    """ " †" where (row, algo)'s configuration hash is in ``stale`` (not the current code's), else ""."""
    return " †" if hash_of(results, row, algo) in (stale or set()) else ""
