"""Every benchmark and probe script imports (a moved module would otherwise break it unseen until it is run)."""

from __future__ import annotations

import pytest

from reproduction.tests.benchmark_scripts import BENCHMARKS, load_benchmark

SCRIPTS = sorted(path.stem for path in [*BENCHMARKS.glob("*.py"), *(BENCHMARKS / "probes").glob("*.py")])


@pytest.mark.parametrize("name", SCRIPTS)
def test_the_script_imports_and_has_a_main(name):
    assert callable(load_benchmark(name).main)
