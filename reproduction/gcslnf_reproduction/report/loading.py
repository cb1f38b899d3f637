"""Reading a results folder: one configuration per (row, column) cell, never a mix, one run per seed, and which
are stale; the runs of no table's column (a sweep's variants) kept apart."""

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
from gcslnf_reproduction.tables import ROWS


class NothingToReport(ValueError):
    """A results folder without a run that the tables show: the report leaves its former tables as they are."""


@dataclass
class Loaded:
    """The result files of a folder: one configuration per (row, label) cell of a table (``shown``), the other
    configurations found for such a cell (``others``: (row, label) -> hash -> runs), the cells of no table's column
    (``apart``: a sweep's variants, one configuration each, for ``load_results``), the hashes that are not the
    current code's (``stale``), the files that could not be read (``unread``: file -> why) and the copies of a run
    read once (``copies``: file -> the file of the same row, label, seed and configuration that counts instead)."""

    shown: Results
    others: dict[tuple[str, str], dict[str, list[dict]]] = field(default_factory=dict)
    stale: set[str] = field(default_factory=set)
    unread: dict[str, str] = field(default_factory=dict)
    apart: Results = field(default_factory=dict)
    copies: dict[str, str] = field(default_factory=dict)


def run_label(configuration: dict) -> str:
    variant = configuration.get("variant", "")
    return f"{configuration['algo']}-{variant}" if variant else configuration["algo"]


def run_file_name(configuration: dict) -> str:
    """The name of the run's own result file, ``<row>__<label>__seed<seed>.json`` (a kept stale copy adds its hash)."""
    return f"{configuration['row']}__{run_label(configuration)}__seed{configuration['seed']}.json"


def in_tables(row: str, label: str) -> bool:
    """Whether a table has a column for ``label`` in ``row`` (an algorithm of the row, without a variant)."""
    return label in ROWS[row].all_algorithms


def _is_current(run: dict) -> bool:
    current = current_configuration(run["configuration"])
    return current is not None and configuration_hash(current) == run.get("configuration_hash")


def _one_run(files: list[tuple[Path, dict]], copies: dict[str, str]) -> dict:
    """The result that counts of the files of one run (row, label, seed, configuration): the run's own file, else
    the first by name; the others go into ``copies`` (file -> the one that counts)."""
    path, result = next(((path, result) for path, result in files if path.name == run_file_name(result["configuration"])),
                        files[0])  # fmt: skip
    copies.update({str(other): str(path) for other, _ in files if other != path})
    return result


def load_grid(results: Path) -> Loaded:
    """Every result file under ``results`` (checkpoints aside), grouped by row and label (the algorithm with its
    variant: ``gcslnf-batch512``) and configuration hash, one run per seed: of several files of one (row, label,
    seed, configuration), such as a stale copy kept (``<name>.<hash>.json``) and its configuration run again, the
    run's own file counts (else the first by name), the others are ``copies``. Each cell shows one configuration,
    never a mix: the current code's if it has runs, else the one with the most runs (then the lowest hash). Runs
    sorted by seed; the cells of no table's column are ``apart``. A file that ``load_result`` refuses (a field
    malformed, a final evaluation without its row's metrics, ...) is ``unread``."""
    found: dict[tuple[str, str], dict[str, dict[int, list[tuple[Path, dict]]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list))
    )
    loaded = Loaded(shown={})
    for path in sorted(results.glob("*/*.json")):
        try:
            result = load_result(path)
        except DamagedResult as error:
            loaded.unread[str(path)] = str(error)
            continue
        configuration_ = result["configuration"]
        digest = cell_hash(configuration_) if "configuration_hash" in result else "format 1"
        found[configuration_["row"], run_label(configuration_)][digest][configuration_["seed"]].append((path, result))
    for cell, by_seed in found.items():
        by_hash = {digest: [_one_run(files, loaded.copies) for _, files in sorted(runs.items())]
                   for digest, runs in by_seed.items()}  # fmt: skip
        current = {digest for digest, runs in by_hash.items() if all(_is_current(run) for run in runs)}
        loaded.stale |= set(by_hash) - current
        shown = min(by_hash, key=lambda digest: (digest not in current, -len(by_hash[digest]), digest))
        (loaded.shown if in_tables(*cell) else loaded.apart)[cell] = by_hash.pop(shown)
        if by_hash and in_tables(*cell):
            loaded.others[cell] = dict(by_hash)
    return loaded


def load_results(results: Path) -> Results:
    """The cells of ``load_grid(results)``, those of the tables (``shown``) and the others (``apart``: a sweep's
    variants): one configuration per (row, label), one run per seed, runs sorted by seed."""
    loaded = load_grid(results)
    return {**loaded.shown, **loaded.apart}


def left_out(loaded: Loaded) -> str:
    """What the report's count of result files leaves out, as " (...)" ("" for nothing): the runs of no table's
    column (a sweep's variants) and the copies of a run counted once."""
    notes = []
    if loaded.apart:
        runs = sum(len(runs) for runs in loaded.apart.values())
        labels = sorted({label for _, label in loaded.apart})
        named = ", ".join(labels[:5]) + (f" and {len(labels) - 5} more" if len(labels) > 5 else "")
        notes.append(f"{runs} run{'s' if runs > 1 else ''} of no column of the tables left out ({named})")
    if loaded.copies:
        notes.append(f"{len(loaded.copies)} cop{'ies' if len(loaded.copies) > 1 else 'y'} of a run counted once")
    return f" ({'; '.join(notes)})" if notes else ""


def nothing_to_report(loaded: Loaded, results: Path, out: Path) -> NothingToReport:
    """The error of a folder without a run that the tables show, naming it and what it holds instead."""
    holds = [f"{len(loaded.unread)} unreadable file(s), e.g. {next(iter(loaded.unread.values()))}"] if loaded.unread else []
    holds += [f"runs of no column of the tables{left_out(loaded)}"] if loaded.apart else []
    return NothingToReport(f"{results} holds no run that the tables show ({'; '.join(holds) or 'no result file'}): "
                           f"{out / 'tables.md'} and {out / 'summary.md'} are left as they were")  # fmt: skip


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
