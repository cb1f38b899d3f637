"""The examples a user copies, each run as a user runs it (its own process) at a tiny budget, and what it prints read
back: a finite final distance where one should be, the zoo's files where the zoo example writes them. Each example
says in its docstring what it shows and how to run it, and sets the torch settings the package's runs use."""

from __future__ import annotations

import ast
import importlib.util
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

EXAMPLES = Path(__file__).parents[1] / "examples"
NUMBER = r"(-?\d+\.\d+)"
needs_robotics = pytest.mark.skipif(
    importlib.util.find_spec("gymnasium_robotics") is None,
    reason="the example needs gymnasium-robotics: pip install 'sb3-gcslnf[robotics]'",
)


def run(command: list[str], cwd: Path, **environment: str) -> str:
    """Run ``command`` and return its output; fail with it when the command fails."""
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=300,
                          env={**os.environ, **environment})  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


def example(name: str, *arguments: str, cwd: Path) -> str:
    return run([sys.executable, str(EXAMPLES / name), *arguments], cwd)


def numbers(pattern: str, output: str) -> list[float]:
    """The numbers ``pattern``'s groups catch in ``output``; fail with the output when it does not match."""
    found = re.search(pattern, output)
    assert found, output
    return [float(group) for group in found.groups()]


@pytest.mark.parametrize("path", sorted(EXAMPLES.iterdir()), ids=lambda path: path.name)
def test_each_example_says_what_it_shows_and_the_command_that_runs_it(path):
    text = path.read_text()
    if path.suffix == ".py":
        docstring = ast.get_docstring(ast.parse(text))
        assert docstring and f"python examples/{path.name}" in docstring
    else:
        assert path.suffix == ".sh" and f"bash examples/{path.name}" in text.split("\nset -euo pipefail")[0]
    if path.name != "render_envs.py":  # the pictures train nothing
        assert "configure_torch_for_small_networks(1)" in text


def test_a_goal_env_written_from_scratch_trains_with_gcslnf(tmp_path):
    output = example("goal_env_from_scratch.py", "--steps", "300", "--episodes", "5", cwd=tmp_path)
    after, spread, before = numbers(rf"final distance {NUMBER} \+- {NUMBER} over 5 greedy episodes \(before training: "
                                    rf"{NUMBER}\)", output)  # fmt: skip
    assert all(0 <= value <= 2 * math.sqrt(2) for value in (after, spread, before))  # inside the square's diagonal


@needs_robotics
def test_fetch_reach_trains_with_gcslnf_under_gymnasium_robotics_own_id(tmp_path):
    output = example("fetch_reach.py", "--steps", "150", "--episodes", "2", cwd=tmp_path)
    distance, spread, success = numbers(rf"on FetchReach-v4, 150 env steps: final distance {NUMBER} \+- {NUMBER}, "
                                        rf"success rate {NUMBER} over 2 greedy episodes", output)  # fmt: skip
    assert 0 < distance < 2 and spread >= 0 and success in (0.0, 0.5, 1.0)


def test_sac_rewarded_by_p_phi_trains_p_phi_and_is_evaluated(tmp_path):
    output = example("sac_learned_reward.py", "--steps", "150", "--episodes", "2", cwd=tmp_path)
    distance, spread, success, loss = numbers(rf"final distance {NUMBER} \+- {NUMBER}, success rate {NUMBER} over 2 "
                                              rf"greedy episodes; p_phi's last loss {NUMBER}", output)  # fmt: skip
    assert distance >= 0 and spread >= 0 and success in (0.0, 0.5, 1.0)
    assert math.isfinite(loss) and loss > 0  # p_phi trained after the first two of three episodes


@needs_robotics
@pytest.mark.skipif(shutil.which("bash") is None, reason="the zoo example is a bash script")
def test_the_zoo_example_trains_plays_plots_and_searches_on_a_point_maze(tmp_path):
    pytest.importorskip("rl_zoo3", reason="the zoo example needs rl-zoo3: pip install 'sb3-gcslnf[zoo]'")
    output = run(["bash", str(EXAMPLES / "zoo_point_maze.sh")], tmp_path, STEPS="300", TRIALS="2", EPISODES="1",
                 LOGS="logs", PYTHON=sys.executable)  # fmt: skip
    logs = tmp_path / "logs"
    (played,) = numbers(rf"1 episodes, mean final distance {NUMBER}", output)  # enjoy's summary
    (curve,) = numbers(rf"PointMaze_UMaze-v3_1: final distance {NUMBER} at 300 steps", output)  # the plot's
    assert 0 <= played < 10 and 0 <= curve < 10  # distances within the maze
    assert (logs / "gcslnf" / "PointMaze_UMaze-v3_1" / "PointMaze_UMaze-v3.zip").exists()
    assert (logs / "gcslnf_PointMaze_UMaze-v3_final_distance.png").stat().st_size > 0
    (report,) = (logs / "search" / "gcslnf").glob("report_*.csv")
    values = pd.read_csv(report)["value"]
    assert len(values) == 2 and all(values < 0)  # minus a final distance, trial by trial
