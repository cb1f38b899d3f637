"""The software a result was produced with, for the header of every benchmark and experiment result."""

from __future__ import annotations

import importlib.metadata
import platform

DISTRIBUTIONS = ("sb3-gcslnf", "torch", "stable-baselines3", "gymnasium", "numpy", "gymnasium-robotics", "mujoco")


def versions() -> dict[str, str]:
    """Python, the machine and each of ``DISTRIBUTIONS`` -> its installed version (or "not installed")."""
    found = {"python": platform.python_version(), "machine": platform.machine()}
    for name in DISTRIBUTIONS:
        try:
            found[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


def versions_line() -> str:
    """``versions()`` as one line: "python 3.11.7, x86_64, sb3-gcslnf 0.1.0, torch ..."."""
    found = versions()
    machine = found.pop("machine")
    python = found.pop("python")
    return ", ".join([f"python {python}", machine, *(f"{name} {version}" for name, version in found.items())])
