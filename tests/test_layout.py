"""The library stands alone: no module of it imports the reproduction beside it; every module of both is short."""

from __future__ import annotations

import ast
import pkgutil
import subprocess
import sys
from pathlib import Path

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


LAYERS = {"envs": 0, "extras": 0, "common": 1, "distances": 2, "gcslnf": 3, "gcsl": 3, "wgcsl": 3, "crl": 3, "her_a2c": 3,
          "her": 3, "algorithms": 4, "zoo": 5, "__init__": 5}  # fmt: skip


def package_imports() -> dict[str, set[str]]:
    """Module -> the package's modules it imports (at any depth of its code), from the source."""
    root = Path(sb3_gcslnf.__file__).parent
    graph: dict[str, set[str]] = {}
    for path in root.rglob("*.py"):
        name = ".".join(("sb3_gcslnf", *path.relative_to(root).with_suffix("").parts)).removesuffix(".__init__")
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sb3_gcslnf"):
                found.add(node.module)
            elif isinstance(node, ast.Import):
                found |= {alias.name for alias in node.names if alias.name.startswith("sb3_gcslnf")}
        graph[name] = found
    return graph


def layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS[parts[1] if len(parts) > 1 else "__init__"]


def test_no_module_imports_one_of_a_higher_layer_and_no_import_cycle():
    graph = package_imports()
    upward = [f"{module} -> {target}" for module, targets in graph.items() for target in targets
              if layer(target) > layer(module)]  # fmt: skip
    assert not upward
    algorithm_folders = {name for name, level in LAYERS.items() if level == 3}
    across = [f"{module} -> {target}" for module, targets in graph.items() for target in targets
              if layer(module) == layer(target) == 3 and module.split(".")[1] != target.split(".")[1]]  # fmt: skip
    assert not across, f"one algorithm folder imports another ({algorithm_folders})"
    visiting, done = set(), set()

    def visit(module: str, path: tuple[str, ...]) -> None:
        assert module not in visiting, " -> ".join((*path, module))
        if module in done:
            return
        visiting.add(module)
        for target in graph.get(module, ()):
            if target in graph and target != module:
                visit(target, (*path, module))
        visiting.discard(module)
        done.add(module)

    for module in graph:
        visit(module, ())


MAX_LINES = 300  # short files with one job each


def test_no_module_of_either_package_is_over_300_lines():
    root = Path(sb3_gcslnf.__file__).parents[1]
    modules = [*(root / "sb3_gcslnf").rglob("*.py"), *(root / "reproduction" / "gcslnf_reproduction").rglob("*.py")]
    assert len(modules) > 100  # both packages were found
    long = {str(path.relative_to(root)): n for path in modules if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long, f"over {MAX_LINES} lines (split by job): {long}"
