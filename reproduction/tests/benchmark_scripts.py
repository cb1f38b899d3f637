"""Scripts of ``reproduction/benchmarks/`` imported from their paths for tests (``benchmarks`` is no package)."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

BENCHMARKS = Path(__file__).parents[1] / "benchmarks"


def load_benchmark(name: str) -> ModuleType:
    """``reproduction/benchmarks/<name>.py`` (a benchmark users run) or ``reproduction/benchmarks/probes/<name>.py``
    (a probe behind a finding) as a module."""
    path = BENCHMARKS / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path if path.exists() else BENCHMARKS / "probes" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
