"""The sdist and wheel that ``python -m build`` makes pass ``twine check --strict``: their metadata is complete
and the README, their long description, renders as a package index shows it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

for module in ("build", "twine"):
    pytest.importorskip(module, reason=f"{module} is not installed: the dev extra has it (pip install -e '.[dev]')")

ROOT = Path(__file__).parents[1]


def test_the_sdist_and_wheel_pass_twine_check(tmp_path):
    build = [sys.executable, "-m", "build", "--outdir", str(tmp_path), str(ROOT)]  # an isolated build environment
    built = subprocess.run(build, capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stdout[-3000:] + built.stderr[-3000:]
    distributions = sorted(tmp_path.glob("sb3_gcslnf-*"))
    assert sorted(path.suffix for path in distributions) == [".gz", ".whl"], distributions  # one sdist, one wheel
    check = [sys.executable, "-m", "twine", "check", "--strict", *map(str, distributions)]
    checked = subprocess.run(check, capture_output=True, text=True, timeout=300)
    assert checked.returncode == 0, checked.stdout + checked.stderr
