"""How the report writes a cell, a setting shared by runs, and the versions behind them."""

from __future__ import annotations

from collections import defaultdict

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.levels import not_learned
from gcslnf_reproduction.tables import TableRow

Levels = dict[str, dict[str, dict[str, float]]]  # row -> "stay" / "random" -> metric -> level (``levels.json``)

METRIC_NAMES = {"distance": "final distance", "orientation_distance": "orientation", "position_distance": "position",
                "puck_distance": "puck", "ee_distance": "end-effector", "velocity_distance": "velocity"}  # fmt: skip
NOT_IN_PAPER = "—"  # the paper's cell of an extra column
NOT_LEARNED_MARK = " ∅"
NOT_LEARNED_LEGEND = ("∅: within 5% of the row's stay level or farther, so not learned (not marked where the stay level "
                      "is 0, as for the cars' velocity, which an agent at rest meets)")  # fmt: skip


def cell(mean: float, std: float, bold: bool, seeds: int | None = None) -> str:
    text = f"{mean:.3f} ± {std:.3f}"
    text = f"**{text}**" if bold else text
    return text if seeds is None else f"{text} ({seeds})"


def setting(results: Results, key: str, rows: list[str] | None = None) -> str:
    """The value of configuration ``key`` shared by the runs (of ``rows``), or the values found."""
    values = sorted({run["configuration"][key] for (row, _), runs in results.items() if rows is None or row in rows
                     for run in runs})  # fmt: skip
    return " / ".join(map(str, values)) or "none"


def budget(row: TableRow, results: Results) -> str:
    """The env steps of the row's runs (its budget when it has none yet)."""
    steps = setting(results, "steps", [row.name])
    return f"{row.steps} steps, no runs" if steps == "none" else f"{steps} steps"


def versions_text(results: Results) -> str:
    """The software of the runs (python, torch, SB3, ...), each with every version that occurs."""
    found: dict[str, set[str]] = defaultdict(set)
    for runs in results.values():
        for run in runs:
            for name, version in run["versions"].items():
                found[name].add(version)
    return ", ".join(f"{name} {' / '.join(sorted(versions))}" for name, versions in found.items()) or "none"


def settings_text(results: Results) -> str:
    """The evaluation settings of the runs, each with every value that occurs."""
    return (f"{setting(results, 'final_episodes')} greedy final episodes, a curve point every "
            f"{setting(results, 'eval_freq')} env steps from {setting(results, 'eval_episodes')} episodes")  # fmt: skip


def learned_mark(value: float, row: str, metric: str, levels: Levels) -> str:
    """``NOT_LEARNED_MARK`` where ``value`` learned nothing against the row's stay level (none where it is 0)."""
    stay = levels.get(row, {}).get("stay", {}).get(metric)
    return NOT_LEARNED_MARK if stay and not_learned(value, stay) else ""


def levels_cell(row: str, metric: str, levels: Levels) -> str:
    """The row's stay and random levels of ``metric``, "stay / random", or "not measured"."""
    if row not in levels:
        return "not measured"
    return f"{levels[row]['stay'][metric]:.3f} / {levels[row]['random'][metric]:.3f}"
