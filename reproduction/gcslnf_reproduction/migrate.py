"""Result files of older formats, brought to the current one in place: finished runs are core-hours, so a change
of format migrates them rather than rerunning them; and a sweep's run adopted as another spec's when both are
one configuration (a variant whose setting became the default), or moved to another env reading's name when an
env default changes.

Format 1 recorded the spec, the env's given kwargs, the model class and the model's constructor arguments, but
no configuration hash and not the resolved arguments of the env, the policy, the replay buffer or the distance.
Its migration keeps every recorded value and takes the unrecorded ones from the current code, which is sound
where those defaults did not change since the run (every option added since format 1 was added off by default);
a recorded value that differs from the current code's gives the file another hash, so ``run`` names it stale.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

from gcslnf_reproduction.files import DamagedResult, load_result
from gcslnf_reproduction.identity import (
    configuration,
    configuration_hash,
    current_configuration,
    differences,
    env_configuration,
    plain,
)
from gcslnf_reproduction.readings import FORMER_UNITS, REPORTING_ONLY, reporting_factors
from gcslnf_reproduction.runs import RESULT_FORMAT
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.common.checkpoints import write_atomically

ASSUMED = "env, policy, replay buffer and distance arguments beyond those recorded: the defaults of the migrating code"


def _is_repr(value: Any) -> bool:
    """Whether a recorded override is an object's repr (``NormalActionNoise(mu=...)``), which cannot be rebuilt."""
    return isinstance(value, str) and "(" in value


def _spec_of(recorded: dict[str, Any]) -> RunSpec:
    """The spec to resolve a format-1 configuration with: its fields and its overrides, but those recorded as an
    object's repr (the hyperparameters hold them as they were resolved)."""
    spec = RunSpec.of(recorded)
    return replace(spec, overrides=tuple((name, value) for name, value in spec.overrides if not _is_repr(value)))


def migrate_format_1(result: dict[str, Any]) -> dict[str, Any]:
    """A format-1 result with the format-2 configuration (recorded values kept, the rest resolved now) and hash."""
    recorded = result["configuration"]
    spec = _spec_of(recorded)
    current = configuration(spec)
    migrated = {
        **current,
        "overrides": recorded.get("overrides", []),
        "env_kwargs": recorded.get("env_kwargs", current["env_kwargs"]),
        "model_class": recorded.get("model_class", current["model_class"]),
        "hyperparameters": {**current["hyperparameters"], **recorded.get("hyperparameters", {})},
        "package_version": result.get("versions", {}).get("sb3-gcslnf"),
        "git_commit": None,
    }
    return {"format": 2, **result, "configuration": migrated, "configuration_hash": configuration_hash(migrated),
            "migrated": {"from_format": 1, "assumed": ASSUMED}}  # fmt: skip


def migrate_file(path: Path) -> str:
    """Migrate one result file in place; a line saying what it is now. A file that is damaged, of a format this
    code does not know (anything but the integers 1 and 2: ``load_result`` refuses it) or whose format-1
    configuration does not build is left as it is, with a line "<path>: not migrated, <why>"."""
    try:
        result = load_result(path)
    except DamagedResult as error:
        return f"{path}: not migrated, {error}"
    found = result.get("format", 1)
    if found == RESULT_FORMAT:
        return f"{path}: format {found} already"
    try:
        migrated = migrate_format_1(result)
    except (ValueError, TypeError, KeyError) as error:
        return f"{path}: not migrated, its format-1 configuration does not build ({type(error).__name__}: {error})"
    write_atomically(path, json.dumps(migrated, indent=1))
    current = current_configuration(migrated["configuration"])
    if current is None:
        state = "stale (its spec no longer builds)"
    elif configuration_hash(current) == migrated["configuration_hash"]:
        state = "current"
    else:
        state = "stale (" + ("; ".join(differences(migrated["configuration"], current)) or "unrecorded settings") + ")"
    return f"{path}: format 1 -> {RESULT_FORMAT}, {state}"


def migrate_folder(results: Path) -> Iterator[str]:
    """Migrate every result file under ``results`` (``<row>/<run>.json``, checkpoints aside), a line per file;
    a file that resolves outside ``results`` (a link) is not migrated."""
    from gcslnf_reproduction.paths import OutsideResults, inside

    for path in sorted(results.glob("*/*.json")):
        try:
            inside(results, path)
        except OutsideResults as error:
            yield f"{path}: not migrated, {error}"
            continue
        yield migrate_file(path)


def adopt(source: Path, spec: RunSpec, results: Path, why: str) -> Path:
    """Write the finished run in ``source`` as ``spec``'s result under ``results``, when the run's configuration,
    with ``spec``'s variant, overrides and env keywords, hashes as ``spec``'s does with the current code (the run
    of a variant or an env reading whose setting became the default). Its recorded values are kept, but for the
    ``REPORTING_ONLY`` env arguments: a run that reported a metric in another unit has it rescaled (``final`` and
    every curve point). ``relabelled`` names its source, ``why`` and the factors. A ValueError naming the
    differences otherwise."""
    result = load_result(source)
    current = configuration(spec)
    env_id, env_kwargs = ROWS[spec.row].env_id, dict(spec.env_kwargs)
    recorded_env = result["configuration"]["env"]
    units = {key: recorded_env.get(key, FORMER_UNITS[key]) for key in REPORTING_ONLY if key in current["env"]}
    factors = reporting_factors(env_id, env_kwargs, {**env_kwargs, **units})
    recorded = {**result["configuration"], "variant": spec.variant, "overrides": plain(spec.overrides),
                "env_overrides": current["env_overrides"], "env_kwargs": current["env_kwargs"],
                "env": {**recorded_env, **{key: current["env"][key] for key in units}}}  # fmt: skip
    digest = configuration_hash(current)
    if configuration_hash(recorded) != digest:
        raise ValueError(f"{source} is not a run of {spec.name}: {'; '.join(differences(recorded, current))}")
    adopted = {**result, "configuration": recorded, "configuration_hash": digest,
               "final": rescaled(result["final"], factors), "curve": [rescaled(point, factors) for point in result["curve"]],
               "relabelled": {"from": str(source), "why": why, **({"rescaled": factors} if factors else {})}}  # fmt: skip
    path = spec.result_file(results)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, json.dumps(adopted, indent=1))
    return path


def rescaled(figures: dict[str, Any], factors: dict[str, float]) -> dict[str, Any]:
    """``figures`` with each metric of ``factors`` multiplied by its factor."""
    return {key: value * factors[key] if key in factors else value for key, value in figures.items()}


def move_to_reading(source: Path, reading: str, env_overrides: dict[str, Any], why: str) -> Path:
    """Rewrite the finished run in ``source`` (``<results>/<row>/<name>.json``) as a run of the env reading
    ``reading`` (the variant of that name, "" for the registered env, with the env keywords ``env_overrides``) in
    the same results folder, and remove ``source``: when an env default changes, the former default's runs become
    a named reading's, and the runs of the reading that became the default the default's.

    The run's recorded env must be what the reading's keywords resolve to now, on every argument it recorded. An
    argument it did not record (added to the env after the run, off by default) takes its value now, so a default
    that changed since the run must be named in ``env_overrides``. A ValueError naming the differences otherwise,
    for a run with algorithm overrides (not an env reading's alone), and where the new name holds another run."""
    result = load_result(source)
    recorded = result["configuration"]
    if recorded["overrides"]:
        raise ValueError(f"{source} is not an env reading's run alone: its overrides are {recorded['overrides']}")
    spec = replace(RunSpec.of(recorded), variant=reading, env_overrides=tuple(env_overrides.items()))
    env = plain(env_configuration(ROWS[spec.row].env_id, spec.env_kwargs))  # in the form a result's json holds
    changed = [f"{key} {value!r} -> {env.get(key)!r}" for key, value in recorded["env"].items() if env.get(key) != value]
    if changed:
        raise ValueError(f"{source} is not a run of the reading {reading!r}: {'; '.join(changed)}")
    path = spec.result_file(source.parents[1])
    if path != source and path.exists():
        raise ValueError(f"{path} holds another run; move it to its own reading first")
    moved = {**recorded, "variant": reading, "env_overrides": plain(spec.env_overrides),
             "env_kwargs": plain(spec.env_kwargs), "env": env}  # fmt: skip
    write_atomically(path, json.dumps({**result, "configuration": moved, "configuration_hash": configuration_hash(moved),
                                       "relabelled": {"from": str(source), "why": why}}, indent=1))  # fmt: skip
    if path != source:
        source.unlink()
    return path
