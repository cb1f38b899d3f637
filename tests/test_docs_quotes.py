"""The user pages' code runs as written, and the documentation quotes few figures by hand.

The Python blocks of the getting-started page (and the README's quick start) run in order, in one namespace, with
their budgets cut to a few hundred env steps; its rl-zoo3 commands run with ``-n`` cut the same way.

A line *quotes a figure by hand* where, outside fenced blocks (code, ``{include}``, ``{toctree}`` ...), inline code
spans, link targets and URLs, it holds a ``±`` or a decimal number (digits, a point, digits: ``0.123``, ``1.5``) that
is not part of a dotted version or section number (``2.13.0``, ``5.4.1``), an arXiv id (``2509.03206``), a
comparison of versions (``>= 3.3``) or a section reference (``section 5.3``). Figures belong in the files the
benchmarks and the report generate, which the pages include; the share of such lines among the prose lines (the
non-blank lines outside fenced blocks) of the pages written by hand (the docs' Markdown sources and the files outside
``reproduction/`` that they include) is held at 2% at most, over the whole site.
"""

from __future__ import annotations

import ast
import re
import shlex
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]

# --- the pages' code ------------------------------------------------------------------------------------------------

TINY_STEPS, TINY_EPISODES, TINY_SAVE_FREQ = 300, 2, 100


class TinyBudgets(ast.NodeTransformer):
    """``x.learn(N, ...)`` -> ``x.learn(300, ...)``, ``n_episodes=N`` -> 2, ``save_freq=N`` -> 100."""

    def visit_Call(self, node: ast.Call) -> ast.Call:
        self.generic_visit(node)
        if isinstance(node.func, ast.Attribute) and node.func.attr == "learn" and node.args:
            node.args[0] = ast.Constant(TINY_STEPS)
        for keyword in node.keywords:
            if keyword.arg in ("n_episodes", "save_freq"):
                keyword.value = ast.Constant(TINY_EPISODES if keyword.arg == "n_episodes" else TINY_SAVE_FREQ)
        return node


def fenced(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```$", text, flags=re.S | re.M)


def run_blocks(blocks: list[str], where: Path) -> dict:
    """Run ``blocks`` in order, in one namespace, in the folder ``where``, at tiny budgets."""
    assert blocks
    namespace: dict = {"__name__": "__docs__"}
    for number, block in enumerate(blocks, 1):
        tree = ast.fix_missing_locations(TinyBudgets().visit(ast.parse(block)))
        code = compile(tree, f"<block {number}>", "exec")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the fallbacks' one-time warnings are the page's subject, not a failure
            exec(code, namespace)
    return namespace


def test_the_getting_started_python_blocks_run_in_order(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = run_blocks(fenced((ROOT / "docs" / "getting_started.md").read_text(), "python"), tmp_path)
    assert namespace["model"].num_timesteps == TINY_STEPS  # the last block trains a fresh model
    assert sorted(path.name for path in (tmp_path / "checkpoints").glob("*.zip"))  # the callback block saved
    assert (tmp_path / "reach.zip").exists() and (tmp_path / "reach_buffer.pkl").exists()
    assert any((tmp_path / "runs").glob("GCSLNF_*/events.out.tfevents.*"))


def test_the_readme_quick_start_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    quick_start = (ROOT / "README.md").read_text().split("## Quick start", 1)[1].split("\n## ", 1)[0]
    namespace = run_blocks(fenced(quick_start, "python")[:1], tmp_path)
    assert namespace["final"]["distance"].shape == (TINY_EPISODES,)


def test_the_front_page_of_the_docs_shows_the_readme_quick_start():
    quick_start = (ROOT / "README.md").read_text().split("## Quick start", 1)[1].split("\n## ", 1)[0]
    index = (ROOT / "docs" / "index.md").read_text().split("## Quick start", 1)[1].split("\n## ", 1)[0]
    assert fenced(index, "python") == fenced(quick_start, "python")


def test_the_getting_started_zoo_commands_run(tmp_path):
    """The page's shell block, run by bash with each zoo command's budget cut (``-n`` and the evaluations)."""
    (block,) = fenced((ROOT / "docs" / "getting_started.md").read_text(), "bash")
    budget = {
        "train": f"-n {TINY_STEPS} --eval-freq {TINY_SAVE_FREQ} --eval-episodes 2",
        "enjoy": "-n 60",
    }
    script, commands = ["set -euo pipefail"], []
    for line in block.splitlines():
        command = line.split("#", 1)[0].rstrip()
        if command.startswith("python -m sb3_gcslnf.zoo "):
            commands.append(command.split()[3])
            command = f"{shlex.quote(sys.executable)}{command[len('python') :]} {budget[commands[-1]]}"
        script.append(command)
    assert commands == ["train", "enjoy"]
    done = subprocess.run(["bash", "-c", "\n".join(script)], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert (tmp_path / "logs" / "gcslnf" / "sb3_gcslnf-PointMass-v0_1" / "sb3_gcslnf-PointMass-v0.zip").exists()


# --- figures quoted by hand ------------------------------------------------------------------------------------------

MAX_SHARE = 0.02
FENCE = re.compile(r"^\s*(`{3,}|~{3,})\s*(\{[\w-]+\})?")
PROSE_DIRECTIVES = {"{note}", "{tip}", "{important}", "{warning}", "{seealso}", "{admonition}", "{hint}", "{caution}"}
NOT_FIGURES = re.compile(
    r"`[^`]*`"  # inline code
    r"|\]\([^)]*\)|https?://\S+"  # link targets, URLs
    r"|\b\d{4}\.\d{4,5}\b"  # arXiv ids
    r"|\bsections?\s+\d+(?:\.\d+)*(?:(?:\s*,\s*|\s+and\s+)\d+(?:\.\d+)*)*"  # section references
    r"|[<>=]=?\s*\d+(?:\.\d+)+",  # version bounds
    flags=re.I,
)
FIGURE = re.compile(r"±|(?<![\w.])\d+\.\d+(?![\w.]*\d)")  # not a dotted version or section number (2.13.0, 5.4.1)
INCLUDE = re.compile(r"^```\{include\}\s+(\S+)", flags=re.M)


def prose_lines(text: str) -> list[str]:
    """The non-blank lines outside fenced blocks (code, ``{include}``, ``{toctree}``, ...; admonitions are prose)."""
    lines, fence = [], None
    for line in text.splitlines():
        opening = FENCE.match(line)
        if fence is not None:
            if opening and opening.group(1)[0] == fence[0] and len(opening.group(1)) >= len(fence) and not opening.group(2):
                fence = None
            continue
        if opening and opening.group(2) not in PROSE_DIRECTIVES:
            fence = opening.group(1)
        elif line.strip() and not opening:
            lines.append(line)
    return lines


def quotes_a_figure(line: str) -> bool:
    return FIGURE.search(NOT_FIGURES.sub(" ", line)) is not None


def hand_written_pages() -> list[Path]:
    """The documentation's Markdown sources and the hand-written files they include; a file under ``reproduction/``
    is written by the reproduction's scripts (a generated table), so it is left out."""
    pages = sorted((ROOT / "docs").glob("*.md")) + sorted((ROOT / "docs" / "algorithms").glob("*.md"))
    included = {(page.parent / target).resolve() for page in pages for target in INCLUDE.findall(page.read_text())}
    generated = {path for path in included if path.is_relative_to(ROOT / "reproduction")}
    return pages + sorted(included - generated - set(pages))


def hand_quoted(pages: list[Path]) -> dict[str, tuple[list[str], int]]:
    """Per page (relative to the repository): its lines that quote a figure, and its number of prose lines."""
    counts = {}
    for page in pages:
        lines = prose_lines(page.read_text())
        name = page.relative_to(ROOT).as_posix() if page.is_relative_to(ROOT) else page.name
        counts[name] = ([line for line in lines if quotes_a_figure(line)], len(lines))
    return counts


def assert_few_quoted(pages: list[Path]) -> None:
    counts = hand_quoted(pages)
    quoted = sum(len(lines) for lines, _ in counts.values())
    total = sum(total for _, total in counts.values())
    offending = "\n".join(f"{name}: {line.strip()[:100]}" for name, (lines, _) in counts.items() for line in lines)
    assert quoted <= MAX_SHARE * total, f"{quoted} of {total} prose lines quote a figure by hand:\n{offending}"


def test_the_pages_quote_at_most_2_percent_of_their_lines_by_hand():
    pages = hand_written_pages()
    assert {
        "docs/findings.md",
        "docs/sweeps.md",
        "docs/getting_started.md",
        "docs/algorithms/overview.md",
        "CHANGELOG.md",
        "CONTRIBUTING.md",
    } <= {page.relative_to(ROOT).as_posix() for page in pages}
    assert_few_quoted(pages)


def test_the_count_fails_a_page_full_of_figures(tmp_path):
    page = tmp_path / "page.md"
    page.write_text((ROOT / "reproduction" / "grid" / "tables.md").read_text())  # the report's tables, typed by hand
    with pytest.raises(AssertionError, match="quote a figure by hand"):
        assert_few_quoted([page])


def test_what_counts_as_a_figure_quoted_by_hand():
    assert quotes_a_figure("GCSL-NF ends at 0.336 on the obstacle") and quotes_a_figure("mean ± std over seeds")
    assert quotes_a_figure("1.5 times the budget.")
    for line in (
        "torch 2.13.0 and mujoco 3.11.0, the paper's sections 5.3 and 5.4, arXiv 2509.03206",
        "`future_discount=0.9` with a [link](results/speed.md#a-1.5) and https://example.org/v1.2",
        "mujoco >= 3.3, 30k env steps, 5 seeds, eq. 1-11",
    ):
        assert not quotes_a_figure(line), line
    text = "prose 0.5\n```python\nx = 0.5\n```\n```{include} ../x.md\n:start-line: 2\n```\n:::{note}\nnoted 0.5\n:::\n"
    assert prose_lines(text) == ["prose 0.5", ":::{note}", "noted 0.5", ":::"]
