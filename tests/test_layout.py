"""The library stands alone: no module of it imports the reproduction beside it."""

from __future__ import annotations

import pkgutil
import subprocess
import sys

import sb3_gcslnf


def test_importing_every_library_module_loads_nothing_of_the_reproduction():
    modules = [info.name for info in pkgutil.walk_packages(sb3_gcslnf.__path__, "sb3_gcslnf.")]
    assert len(modules) > 40 and "sb3_gcslnf.zoo.launcher" in modules
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}: importlib.import_module(name)\n"
        "print(sorted(name for name in sys.modules if name.split('.')[0] in ('gcslnf_reproduction', 'reproduction')))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
