"""The optional dependencies, each in a pip extra of the package: a clear error that names the extra to install."""

from __future__ import annotations

import importlib
from types import ModuleType


def require(module: str, extra: str) -> ModuleType:
    """Import ``module``, or raise an ImportError saying which extra of the package brings it."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        raise ImportError(f"{module} is not installed; it comes with pip install 'sb3-gcslnf[{extra}]'") from error
