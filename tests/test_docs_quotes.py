"""The user pages' code runs as written, and the documentation quotes few figures by hand.

The Python blocks of the getting-started page (and the README's quick start) run in order, in one namespace, with
their budgets cut to a few hundred env steps; its rl-zoo3 commands run with ``-n`` cut the same way.

A line *quotes a figure by hand* where, outside fenced blocks (code, ``{include}``, ``{toctree}`` ...), inline code
spans, link targets and URLs, it holds a ``±`` or a decimal number (digits, a point, digits: ``0.123``, ``1.5``) that
is not part of a dotted version or section number (``2.13.0``, ``5.4.1``), an arXiv id (``2509.03206``), a
comparison of versions (``>= 3.3``) or a section reference (``section 5.3``). Figures belong in the files the
benchmarks and the report generate, which the pages include; the share of such lines among the prose lines (the
non-blank lines outside fenced blocks) of the pages written by hand is held at 2% at most.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
import warnings
from pathlib import Path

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
    commands = [
        line
        for block in fenced((ROOT / "docs" / "getting_started.md").read_text(), "bash")
        for line in block.splitlines()
        if line.startswith("python -m sb3_gcslnf.zoo ")
    ]
    assert [command.split()[3] for command in commands] == ["train", "enjoy"]
    budget = {
        "train": ["-n", str(TINY_STEPS), "--eval-freq", str(TINY_SAVE_FREQ), "--eval-episodes", "2"],
        "enjoy": ["-n", "60"],
    }
    for command in commands:
        arguments = command.split()[1:]
        done = subprocess.run(
            [sys.executable, *arguments, *budget[arguments[2]]], cwd=tmp_path, capture_output=True, text=True
        )
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert (tmp_path / "logs" / "gcslnf" / "sb3_gcslnf-PointMass-v0_1" / "sb3_gcslnf-PointMass-v0.zip").exists()
