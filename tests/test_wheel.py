"""The built wheel works without the source tree: the zoo, the grid and the report run from an empty folder."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A virtual environment with the wheel installed, seeing the dependencies of this one."""
    folder = tmp_path_factory.mktemp("wheel")
    build = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(folder), str(ROOT)]  # its own build environment
    subprocess.run(build, check=True, capture_output=True)
    (wheel,) = folder.glob("sb3_gcslnf-*.whl")
    environment = folder / "venv"
    venv.create(environment, system_site_packages=True, with_pip=False)
    python = environment / "bin" / "python"
    subprocess.run(
        [str(python), "-m", "pip", "install", "--no-deps", "--no-index", str(wheel)], check=True, capture_output=True
    )
    return python


def in_empty_folder(python: Path, folder: Path, *arguments: str) -> str:
    folder.mkdir(exist_ok=True)
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    done = subprocess.run([str(python), *arguments], cwd=folder, env=environment, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return done.stdout


def test_the_wheel_imports_from_its_install_and_ships_its_data(installed, tmp_path):
    where = in_empty_folder(installed, tmp_path, "-c", "import sb3_gcslnf; print(sb3_gcslnf.__file__)")
    assert str(ROOT) not in where and str(installed.parents[1]) in where
    data = "from sb3_gcslnf.zoo.launcher import HYPERPARAMS; from sb3_gcslnf.experiments.report import BOUNDS; "
    data += "print((HYPERPARAMS / 'gcslnf.yml').exists(), BOUNDS.exists())"
    assert in_empty_folder(installed, tmp_path, "-c", data).split() == ["True", "True"]


def test_zoo_train_grid_run_and_report_work_from_an_empty_folder(installed, tmp_path):
    zoo = ["-m", "sb3_gcslnf.zoo", "train", "--algo", "gcslnf", "--env", "sb3_gcslnf/PointMass-v0", "-n", "200", "-f", "logs",
           "--eval-freq", "-1", "-params", "batch_size:32", "policy_kwargs:dict(net_arch=[32])"]  # fmt: skip
    in_empty_folder(installed, tmp_path, *zoo)
    assert list((tmp_path / "logs" / "gcslnf").glob("*/sb3_gcslnf-PointMass-v0.zip"))
    grid = ["-m", "sb3_gcslnf.experiments", "run", "--algos", "gcslnf", "--rows", "point_mass", "--seeds", "0",
            "--steps", "300", "--eval-freq", "150", "--eval-episodes", "2", "--final-episodes", "3",
            "--results", "results"]  # fmt: skip
    in_empty_folder(installed, tmp_path, *grid)
    result = json.loads((tmp_path / "results" / "point_mass" / "point_mass__gcslnf__seed0.json").read_text())
    assert result["configuration"]["git_commit"] is None  # no checkout around the installed package
    in_empty_folder(installed, tmp_path, "-m", "sb3_gcslnf.experiments", "report", "--results", "results")
    assert "| point_mass (300 steps) |" in (tmp_path / "tables.md").read_text()
