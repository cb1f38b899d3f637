"""The report of the grid: a one-table summary (GCSL-NF against the paper and the best column), Tables 3 and 4
beside the paper's (the paper's columns, then the extra ones, which the paper has no figure for), an aggregate over
rows (rliable's interquartile mean with 95% stratified bootstrap intervals, each row normalised by its random and
scripted bounds), and one learning-curve figure per row."""

from __future__ import annotations

import json
import warnings
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gcslnf_reproduction.curves import Results, plot_curves
from gcslnf_reproduction.files import DamagedResult, load_result
from gcslnf_reproduction.identity import (
    cell_hash,
    configuration_hash,
    current_configuration,
    differences,
    unseeded,
)
from gcslnf_reproduction.tables import EXTRAS, ROWS, TABLE_3, TABLE_4, TableRow
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.envs import ENVIRONMENTS

METRIC_NAMES = {"distance": "final distance", "orientation_distance": "orientation", "position_distance": "position",
                "puck_distance": "puck", "ee_distance": "end-effector", "velocity_distance": "velocity"}  # fmt: skip
NOT_IN_PAPER = "—"  # the paper's cell of an extra column


# the random and scripted levels (reproduction/benchmarks/envs_bounds.py)
BOUNDS = Path(__file__).with_name("envs_bounds.json")


@dataclass
class Loaded:
    """The result files of a folder: one configuration per (row, label) cell (``shown``), the other configurations
    found for a cell (``others``: (row, label) -> hash -> runs), the hashes that are not the current code's
    (``stale``) and the files that could not be read (``unread``: file -> why)."""

    shown: Results
    others: dict[tuple[str, str], dict[str, list[dict]]] = field(default_factory=dict)
    stale: set[str] = field(default_factory=set)
    unread: dict[str, str] = field(default_factory=dict)


def _label(configuration: dict) -> str:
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
        cells[configuration_["row"], _label(configuration_)][digest].append(result)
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


def _cell(mean: float, std: float, bold: bool, seeds: int | None = None) -> str:
    text = f"{mean:.3f} ± {std:.3f}"
    text = f"**{text}**" if bold else text
    return text if seeds is None else f"{text} ({seeds})"


def _setting(results: Results, key: str, rows: list[str] | None = None) -> str:
    """The value of configuration ``key`` shared by the runs (of ``rows``), or the values found."""
    values = sorted({run["configuration"][key] for (row, _), runs in results.items() if rows is None or row in rows
                     for run in runs})  # fmt: skip
    return " / ".join(map(str, values)) or "none"


def _budget(row: TableRow, results: Results) -> str:
    """The env steps of the row's runs (its budget when it has none yet)."""
    steps = _setting(results, "steps", [row.name])
    return f"{row.steps} steps, no runs" if steps == "none" else f"{steps} steps"


def _hash_of(results: Results, row: str, algo: str) -> str:
    """The cell hash of (row, algo)'s configuration ("format 1" without one), "" without runs."""
    runs = results.get((row, algo), [])
    if not runs:
        return ""
    return cell_hash(runs[0]["configuration"]) if "configuration_hash" in runs[0] else "format 1"


def _stale_mark(results: Results, row: str, algo: str, stale: set[str] | None) -> str:
    """ " †" where (row, algo)'s configuration hash is in ``stale`` (not the current code's), else ""."""
    return " †" if _hash_of(results, row, algo) in (stale or set()) else ""


def row_lines(row: TableRow, results: Results, stale: set[str] | None = None) -> list[str]:
    """Two lines per metric of ``row``, one cell per column (the paper's, then the extra ones): ours (mean ± std
    over seeds, the number of seeds) and the paper's, whose extra cells are "—" (not in the paper); the lowest
    mean of each line in bold (ours: over the columns of the current code's configurations, every column where
    none is), a cell without runs marked missing, a cell whose configuration hash is in ``stale`` (not the current
    code's) marked †."""
    lines = []
    for metric in row.metrics:
        ours = {algo: finals(results, row.name, algo, metric) for algo in row.all_algorithms}
        present = {algo: values.mean() for algo, values in ours.items() if len(values)}
        mark = {algo: _stale_mark(results, row.name, algo, stale) for algo in ours}
        best_ours = min(({algo: mean for algo, mean in present.items() if not mark[algo]} or present).values(), default=None)
        best_paper = min(figure.mean for figure in row.paper[metric].values())
        cells = [(_cell(v.mean(), v.std(), v.mean() == best_ours, len(v)) if len(v) else "missing") + mark[algo]
                 for algo, v in ours.items()]  # fmt: skip
        paper = [_cell(f.mean, f.std, f.mean == best_paper) for f in row.paper[metric].values()]
        paper += [NOT_IN_PAPER] * len(row.extra_algorithms)
        label = f"{row.name} ({_budget(row, results)})"
        lines.append(f"| {label} | {METRIC_NAMES[metric]} | ours | " + " | ".join(cells) + " |")
        lines.append("| | | paper | " + " | ".join(paper) + " |")
    return lines


def rows_of(columns: tuple[str, ...]) -> list[TableRow]:
    """The rows whose paper columns are ``columns`` (``TABLE_3`` or ``TABLE_4``)."""
    return [row for row in ROWS.values() if row.algorithms == columns]


def table(columns: tuple[str, ...], results: Results, title: str, stale: set[str] | None = None) -> str:
    """The table of the rows whose paper columns are ``columns``, with the extra columns (``EXTRAS``) after them."""
    names = [ALGORITHMS[algo].paper_name for algo in (*columns, *EXTRAS[columns])]
    lines = [f"### {title}", "", "| row | metric | | " + " | ".join(names) + " |", "|---|---|---|" + "---|" * len(names)]
    for row in rows_of(columns):
        lines += row_lines(row, results, stale)
    return "\n".join(lines)


def kinds_table(row: TableRow, results: Results, stale: set[str] | None = None) -> str:
    """For a row whose env sorts its episodes into kinds (``EnvEntry.episode_kinds``: the obstacle's routes), each
    column's final distance on each kind apart (mean ± std over seeds; † where its configuration is not the current
    code's, as in ``row_lines``), and each kind's share of the final episodes (the same reset seeds for every
    column); "" for another row or without runs that record the kinds."""
    entry = ENVIRONMENTS[row.env_id]
    if not entry.episode_kinds:
        return ""
    share = f"{entry.episode_kinds[0]}/share"
    recorded = {algo: runs for algo in row.all_algorithms
                if (runs := results.get((row.name, algo))) and all(share in run["final"] for run in runs)}  # fmt: skip
    if not recorded:
        return ""
    first = next(iter(recorded.values()))[0]["final"]
    names = [f"{kind} ({first[f'{kind}/share']:.0%})" for kind in entry.episode_kinds]
    lines = [f"### {row.name}: the final distance by kind of episode", "",
             f"The final episodes split by `info[{entry.episode_kind_key!r}]` (the env's docstring says what each kind "
             "is), with each kind's share of them.", "",
             "| column | all | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]  # fmt: skip
    for algo, runs in recorded.items():
        cells = []
        for metric in ("distance", *(f"{kind}/distance" for kind in entry.episode_kinds)):
            values = np.array([value for run in runs if not np.isnan(value := run["final"].get(metric, np.nan))])
            cells.append(_cell(values.mean(), values.std(), False, len(values)) if len(values) else "—")
        lines.append(
            f"| {ALGORITHMS[algo].paper_name}{_stale_mark(results, row.name, algo, stale)} | " + " | ".join(cells) + " |"
        )
    return "\n".join(lines)


def _has_runs(results: Results, algo: str, tasks: list[tuple[TableRow, str]], stale: set[str] | None) -> bool:
    """Whether ``algo`` has runs of the current code's configuration (not in ``stale``) on every (row, metric)
    task."""
    return all(len(finals(results, row.name, algo, metric)) and not _stale_mark(results, row.name, algo, stale)
               for row, metric in tasks)  # fmt: skip


def normalised_scores(
    columns: tuple[str, ...], results: Results, bounds: dict[str, dict[str, dict[str, float]]], stale: set[str] | None = None
) -> tuple[dict[str, np.ndarray], list[str]]:
    """algo -> (seeds, tasks) scores (random - x) / (random - scripted), 1 = the scripted policy, 0 = random.

    The tasks are the (row, metric) pairs of the rows whose paper columns are ``columns`` where every one of
    the paper's algorithms has runs; the algorithms are the paper's and those extra columns (``EXTRAS``) that
    have runs on every one of these tasks (an extra column with runs on only some is left out), so that every
    score covers the same tasks, on the first seeds that all of them have. Runs count only where their
    configuration is the current code's (not in ``stale``): a cell kept from a former env reading is of another
    env than the bounds'."""
    tasks = [(row, metric) for row in rows_of(columns) for metric in row.metrics
             if all(_has_runs(results, algo, [(row, metric)], stale) for algo in columns)]  # fmt: skip
    if not tasks:
        return {}, []
    scored = [algo for algo in (*columns, *EXTRAS[columns]) if _has_runs(results, algo, tasks, stale)]
    seeds = min(len(finals(results, row.name, algo, metric)) for row, metric in tasks for algo in scored)
    scores = {}
    for algo in scored:
        columns_of_tasks = []
        for row, metric in tasks:
            floor, ceiling = (bounds[row.env_id][kind][metric] for kind in ("random", "scripted"))
            columns_of_tasks.append((floor - finals(results, row.name, algo, metric)[:seeds]) / (floor - ceiling))
        scores[algo] = np.stack(columns_of_tasks, axis=1)
    return scores, [f"{row.name}/{METRIC_NAMES[metric]}" for row, metric in tasks]


@contextmanager
def _numpy_global_seed(seed: int) -> Iterator[None]:
    """Seeds numpy's global random state for the block and restores it after: rliable's ``StratifiedBootstrap``
    draws its resamples with ``np.random.choice``, and its ``random_state`` argument does not reach them."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def aggregate(
    columns: tuple[str, ...], results: Results, bounds: dict, title: str, stale: set[str] | None = None, reps: int = 2000
) -> str:
    """The interquartile mean of the normalised scores with 95% stratified bootstrap intervals (rliable), one line
    per algorithm that ``normalised_scores`` scores."""
    from rliable import library as rly
    from rliable import metrics

    scores, tasks = normalised_scores(columns, results, bounds, stale)
    if not tasks:
        return f"### {title}\n\nNo aggregate yet: no row has runs of every algorithm of the paper's columns."
    with _numpy_global_seed(0):  # the same results give the same intervals
        means, intervals = rly.get_interval_estimates(scores, lambda x: np.array([metrics.aggregate_iqm(x)]), reps=reps)
    seeds = len(next(iter(scores.values())))
    seeds_each = f"{seeds} seed{'s' if seeds > 1 else ''} each"
    lines = [f"### {title}", "", f"IQM of the normalised score over {len(tasks)} tasks ({', '.join(tasks)}), {seeds_each}; "
             "1 = the scripted policy, 0 = random (`reproduction/gcslnf_reproduction/envs_bounds.json`, from "
             "`reproduction/benchmarks/envs_bounds.py`).", "",
             "| algorithm | IQM | 95% CI |", "|---|---|---|"]  # fmt: skip
    for algo in scores:
        low, high = intervals[algo][:, 0]
        lines.append(f"| {ALGORITHMS[algo].paper_name} | {means[algo][0]:.3f} | [{low:.3f}, {high:.3f}] |")
    return "\n".join(lines)


def curve_figure(row: TableRow, results: Results, path: Path) -> bool:
    """The row's learning curves, one panel per metric, one line per algorithm; False without runs."""
    labels = {algo: ALGORITHMS[algo].paper_name for algo in row.all_algorithms}
    return plot_curves(results, row.name, labels, {metric: METRIC_NAMES[metric] for metric in row.metrics}, path)


def _versions(results: Results) -> str:
    """The software of the runs (python, torch, SB3, ...), each with every version that occurs."""
    found: dict[str, set[str]] = defaultdict(set)
    for runs in results.values():
        for run in runs:
            for name, version in run["versions"].items():
                found[name].add(version)
    return ", ".join(f"{name} {' / '.join(sorted(versions))}" for name, versions in found.items()) or "none"


def _resumed(results: Results) -> str:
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
    stale_cells = [(cell, runs) for cell, runs in loaded.shown.items() if _hash_of(loaded.shown, *cell) in loaded.stale]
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


def _settings(results: Results) -> str:
    """The evaluation settings of the runs, each with every value that occurs."""
    return (f"{_setting(results, 'final_episodes')} greedy final episodes, a curve point every "
            f"{_setting(results, 'eval_freq')} env steps from {_setting(results, 'eval_episodes')} episodes")  # fmt: skip


def summary(results: Results, source: Path, stale: set[str] | None = None) -> str:
    """One line per row and metric: GCSL-NF here (mean ± std, seeds), the paper's GCSL-NF, and the best column
    here (the paper's and the extra ones; of the current code's configurations where one is), with a line saying
    where it comes from; what the README shows. A cell whose configuration hash is in ``stale`` (not the current
    code's) is marked †, as in the tables."""
    lines = ["| row | metric | GCSL-NF here | GCSL-NF, paper | best column here |", "|---|---|---|---|---|"]
    for row in ROWS.values():
        for metric in row.metrics:
            ours = {algo: finals(results, row.name, algo, metric) for algo in row.all_algorithms}
            present = {algo: values for algo, values in ours.items() if len(values)}
            mark = {algo: _stale_mark(results, row.name, algo, stale) for algo in present}
            mine = ours["gcslnf"]
            here = _cell(mine.mean(), mine.std(), False, len(mine)) + mark["gcslnf"] if len(mine) else "missing"
            candidates = {algo: values for algo, values in present.items() if not mark[algo]} or present
            best = min(candidates, key=lambda algo: candidates[algo].mean()) if present else None
            best_cell = f"{ALGORITHMS[best].paper_name} {present[best].mean():.3f}{mark[best]}" if best else "missing"
            paper = row.paper[metric]["gcslnf"]
            lines.append(
                f"| {row.name} | {METRIC_NAMES[metric]} | {here} | {paper.mean:.3f} ± {paper.std:.3f} | {best_cell} |"
            )
    note = (f"Written by `python -m gcslnf_reproduction report` from the runs in `{source}` (seeds in brackets; "
            f"{_settings(results)}; {_versions(results)})."
            + (" †: a configuration that is not the current code's, until its runs are redone (the tables say what "
               "changed)." if any("†" in line for line in lines) else ""))  # fmt: skip
    return "\n".join([*lines, "", note])


def report(results: Path, out: Path, bounds_file: Path = BOUNDS) -> str:
    """Write ``out/tables.md`` and ``out/figures/<row>.png`` from the result files; return the tables' text."""
    grid = load_grid(results)
    for reason in grid.unread.values():
        warnings.warn(f"not in the report: {reason}", stacklevel=2)
    loaded = grid.shown
    bounds = json.loads(bounds_file.read_text())["bounds"]
    figures = [row.name for row in ROWS.values() if curve_figure(row, loaded, out / "figures" / f"{row.name}.png")]
    n_runs = sum(len(runs) for runs in loaded.values())
    extras = [ALGORITHMS[algo].paper_name for algo in (*EXTRAS[TABLE_3], *EXTRAS[TABLE_4])]
    sections = [
        "# The paper's Tables 3 and 4, reproduced",
        "",
        f"Generated by `python -m gcslnf_reproduction report --results {results}` from {n_runs} result files. "
        "Final distance to the goal after each row's budget (the same for every algorithm of a row), "
        f"{_settings(loaded)}, reset seeds fixed; mean ± std over seeds (their number in brackets), one "
        "configuration per cell; the paper's figures are its appendix C (5 seeds, its budget unstated). Lowest mean "
        f"of each line in bold. The columns after the paper's ({', '.join(extras)}) are extra baselines, not in the "
        f"paper ({NOT_IN_PAPER}): the HER baselines with rl-zoo3's settings, and the paper's HER rewarded by its "
        f"learned distance p_phi. Versions: {_versions(loaded)}. {_resumed(loaded)}",
        "",
        table(TABLE_3, loaded, "Table 3: discrete actions", grid.stale),
        "",
        table(TABLE_4, loaded, "Table 4: continuous actions", grid.stale),
        "",
        *[text + "\n" for text in (kinds_table(row, loaded, grid.stale) for row in ROWS.values()) if text],
        configurations_section(grid, results),
        "",
        aggregate(TABLE_3, loaded, bounds, "Aggregate over Table 3", grid.stale),
        "",
        aggregate(TABLE_4, loaded, bounds, "Aggregate over Table 4", grid.stale),
        "",
        "### Learning curves",
        "",
        *[f"![{name}](figures/{name}.png)" for name in figures],
    ]
    text = "\n".join(sections) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "tables.md").write_text(text)
    (out / "summary.md").write_text(summary(loaded, results, grid.stale) + "\n")
    return text
