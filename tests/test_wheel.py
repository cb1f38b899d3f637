"""The built wheels work without the source tree: the library's zoo, and the reproduction's grid and report, run
from an empty folder, each wheel installed in a virtual environment that sees this environment's other packages."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


def build_wheel(source: Path, folder: Path, name: str) -> Path:
    build = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(folder), str(source)]  # its own build environment
    subprocess.run(build, check=True, capture_output=True)
    (wheel,) = folder.glob(f"{name}-*.whl")
    return wheel


@pytest.fixture(scope="module")
def wheels(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("wheels")
    return {
        "library": build_wheel(ROOT, folder, "sb3_gcslnf"),
        "reproduction": build_wheel(ROOT / "reproduction", folder, "sb3_gcslnf_reproduction"),
    }


@pytest.fixture(scope="module")
def installed(wheels, tmp_path_factory) -> Path:
    """A virtual environment with both wheels installed. It sees the packages of the environment running the tests
    (however that one was made: a venv, pyenv, the system's) through a path file, which adds their folders after its
    own and runs none of their path files, so that an editable install of this checkout there stays out of sight."""
    environment = tmp_path_factory.mktemp("venv")
    venv.create(environment, with_pip=False)
    python = environment / "bin" / "python"
    own = subprocess.run([str(python), "-c", "import site; print(site.getsitepackages()[0])"], capture_output=True,
                         text=True, check=True).stdout.strip()  # fmt: skip
    install = [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index"]
    subprocess.run([*install, *map(str, wheels.values())], check=True, capture_output=True)
    # after the install: pip would see this checkout there. The package folders this interpreter imports from, in
    # its order: a venv's own, and the base interpreter's where the venv was made with --system-site-packages
    outer = [path for path in sys.path if Path(path).name in ("site-packages", "dist-packages") and Path(path).is_dir()]
    (Path(own) / "outer_environment.pth").write_text("\n".join(dict.fromkeys(outer)) + "\n")
    return python


def in_empty_folder(python: Path, folder: Path, *arguments: str) -> str:
    folder.mkdir(exist_ok=True)
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    done = subprocess.run([str(python), *arguments], cwd=folder, env=environment, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return done.stdout


def test_each_wheel_holds_its_own_package_and_data(wheels):
    library, reproduction = (set(zipfile.ZipFile(wheels[name]).namelist()) for name in ("library", "reproduction"))
    assert {name.split("/")[0] for name in library if "dist-info" not in name} == {"sb3_gcslnf"}
    assert {name.split("/")[0] for name in reproduction if "dist-info" not in name} == {"gcslnf_reproduction"}
    assert "sb3_gcslnf/zoo/hyperparams/gcslnf.yml" in library  # hyperparams/, shipped inside the package
    assert {f"gcslnf_reproduction/{name}.json" for name in ("envs_bounds", "levels", "behaviour")} <= reproduction


def test_the_wheels_import_from_their_install(installed, tmp_path):
    code = "import sb3_gcslnf, gcslnf_reproduction; print(sb3_gcslnf.__file__, gcslnf_reproduction.__file__)"
    for where in in_empty_folder(installed, tmp_path, "-c", code).split():
        assert str(ROOT) not in where and str(installed.parents[1]) in where
    data = "from sb3_gcslnf.zoo.launcher import HYPERPARAMS; from gcslnf_reproduction.report import BOUNDS; "
    data += "print((HYPERPARAMS / 'gcslnf.yml').exists(), BOUNDS.exists())"
    assert in_empty_folder(installed, tmp_path, "-c", data).split() == ["True", "True"]


def test_zoo_train_grid_run_and_report_work_from_an_empty_folder(installed, tmp_path):
    zoo = ["-m", "sb3_gcslnf.zoo", "train", "--algo", "gcslnf", "--env", "sb3_gcslnf/PointMass-v0", "-n", "200", "-f", "logs",
           "--eval-freq", "-1", "-params", "batch_size:32", "policy_kwargs:dict(net_arch=[32])"]  # fmt: skip
    in_empty_folder(installed, tmp_path, *zoo)
    assert list((tmp_path / "logs" / "gcslnf").glob("*/sb3_gcslnf-PointMass-v0.zip"))
    grid = ["-m", "gcslnf_reproduction", "run", "--algos", "gcslnf", "--rows", "point_mass", "--seeds", "0",
            "--steps", "300", "--eval-freq", "150", "--eval-episodes", "2", "--final-episodes", "3",
            "--results", "results"]  # fmt: skip
    in_empty_folder(installed, tmp_path, *grid)
    result = json.loads((tmp_path / "results" / "point_mass" / "point_mass__gcslnf__seed0.json").read_text())
    assert result["configuration"]["git_commit"] is None  # no checkout around the installed package
    in_empty_folder(installed, tmp_path, "-m", "gcslnf_reproduction", "report", "--results", "results")
    assert "| point_mass (300 steps) |" in (tmp_path / "tables.md").read_text()
