"""Result files brought to a new default unit in place: where the only setting of a finished run that differs from
its spec's configuration now is an env argument that changes the unit in which ``info`` reports a metric
(``readings.REPORTING_ONLY``: LiDAR's ``position_unit``), the run is the same run, reported in the other unit. Its
recorded unit becomes the current one and that metric is rescaled, in ``final`` and at every curve point; nothing is
rerun, and ``relabelled`` says what was done."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from gcslnf_reproduction.files import DamagedResult, load_result
from gcslnf_reproduction.identity import configuration_hash, current_configuration, differences
from gcslnf_reproduction.readings import FORMER_UNITS, REPORTING_ONLY, reporting_factors
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.common.checkpoints import write_atomically


def rescaled(figures: dict[str, Any], factors: dict[str, float]) -> dict[str, Any]:
    """``figures`` with each metric of ``factors`` multiplied by its factor."""
    return {key: value * factors[key] if key in factors else value for key, value in figures.items()}


def relabel_units(path: Path, why: str) -> str | None:
    """Relabel the run in ``path`` to the current code's units, in place, when units are all that differs from its
    spec's current configuration; a line saying what was done, or None when nothing was (current already, of another
    difference, or not a readable result)."""
    try:
        result = load_result(path)
    except DamagedResult:
        return None
    recorded = result.get("configuration", {})
    current = current_configuration(recorded)
    if current is None or "configuration_hash" not in result or configuration_hash(current) == result["configuration_hash"]:
        return None
    units = {key for key in REPORTING_ONLY if recorded["env"].get(key, FORMER_UNITS[key]) != current["env"].get(key)}
    changed = differences(recorded, current)
    if not units or any(not line.startswith(tuple(f"env.{key} " for key in units)) for line in changed):
        return None
    spec = RunSpec.of(recorded)
    env_kwargs = dict(spec.env_kwargs)
    source = {**env_kwargs, **{key: recorded["env"].get(key, FORMER_UNITS[key]) for key in units}}
    factors = reporting_factors(ROWS[spec.row].env_id, env_kwargs, source)
    relabelled = {**recorded, "env": {**recorded["env"], **{key: current["env"][key] for key in units}}}
    digest = configuration_hash(relabelled)
    assert digest == configuration_hash(current), f"{path}: relabelling did not make it current"
    note = {"why": why, "units": {key: [source[key], current["env"][key]] for key in units}, "rescaled": factors}
    curve = [rescaled(point, factors) for point in result["curve"]]
    written = {**result, "configuration": relabelled, "configuration_hash": digest, "relabelled": note,
               "final": rescaled(result["final"], factors), "curve": curve}  # fmt: skip
    write_atomically(path, json.dumps(written, indent=1))
    return f"{path}: {'; '.join(changed)}, rescaled {factors}"


def relabel_folder(results: Path, why: str) -> Iterator[str]:
    """``relabel_units`` of every canonical result file under ``results`` (``<row>/<run>.json``), a line for each
    relabelled one."""
    for path in sorted(results.glob("*/*.json")):
        if path.stem.count(".") == 0 and (line := relabel_units(path, why)) is not None:
            yield line
