"""What the tables leave out and why: stale cells, other configurations of a cell, unread files, resumed runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.identity import (
    current_configuration,
    differences,
    unseeded,
)
from gcslnf_reproduction.report.loading import Loaded, hash_of


def resumed_text(results: Results) -> str:
    """Which runs were resumed from a checkpoint, and what that means for comparing them."""
    resumed = [f"{run['configuration']['row']}/{run['configuration']['algo']}/seed {run['configuration']['seed']} at "
               f"{', '.join(map(str, run['resumed_at_steps']))}"
               for runs in results.values() for run in runs if run.get("resumed_at_steps")]  # fmt: skip
    if not resumed:
        return "No run was resumed from a checkpoint."
    were = "run was" if len(resumed) == 1 else "runs were"
    return (
        f"{len(resumed)} {were} resumed from a checkpoint ({'; '.join(resumed)} steps). A resumed run starts a new "
        "episode and new random streams there, so it is another sample of its seed; an uninterrupted run repeats bit "
        "for bit."
    )


def _mean_finals(runs: list[dict]) -> str:
    metrics = [key for key in runs[0]["final"] if key != "is_success"]
    return ", ".join(f"{key} {np.mean([run['final'][key] for run in runs]):.3f}" for key in metrics)


def configurations_section(loaded: Loaded, results: Path) -> str:
    """What the tables leave out and why: stale cells (†) with what changed, the other configurations found for a
    cell (never averaged with the shown one), and the files that could not be read."""
    lines = []
    stale_cells = [(cell, runs) for cell, runs in loaded.shown.items() if hash_of(loaded.shown, *cell) in loaded.stale]
    if stale_cells:
        lines += ["Cells marked † hold a configuration that is not the current code's (rerun them with `run`):", ""]
        for (row, label), runs in stale_cells:
            current = current_configuration(runs[0]["configuration"])
            changed = differences(runs[0]["configuration"], current) if current is not None else ["its spec no longer builds"]
            lines.append(f"- {row} / {label}: {'; '.join(changed) or 'written in result format 1'}")
        lines.append("")
    if loaded.others:
        lines += ["Other configurations in the folder, kept apart from the tables (never averaged with them):", "",
                  "| row | column | configuration | seeds | mean final | differs from the one in the table by |",
                  "|---|---|---|---|---|---|"]  # fmt: skip
        for (row, label), by_hash in loaded.others.items():
            shown = loaded.shown[row, label][0]["configuration"]
            for digest, runs in by_hash.items():
                changed = differences(unseeded(shown), unseeded(runs[0]["configuration"]))
                text = "; ".join(changed) or "no recorded setting"
                lines.append(f"| {row} | {label} | {digest} | {len(runs)} | {_mean_finals(runs)} | {text} |")
        lines.append("")
    if loaded.unread:
        lines += [f"{len(loaded.unread)} file(s) under {results} could not be read and are not in the tables:", ""]
        lines += [f"- {reason}" for reason in loaded.unread.values()]
        lines.append("")
    return "\n".join(["### Configurations", "", *(lines or ["Every cell holds one configuration, the current code's."])])
