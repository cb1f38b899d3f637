"""Small grid runs for the tests: a tiny one, and one that "dies" part-way, for the tests of resuming."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from gcslnf_reproduction import runs
from gcslnf_reproduction.identity import configuration, configuration_hash
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec
from gcslnf_reproduction.tables import ROWS


def killed_after_the_first_checkpoint(spec: RunSpec, results: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run ``spec`` until its second curve point, where the process "dies" (after its first checkpoint)."""
    killed_at_point(spec, results, monkeypatch, 2)


TINY = dict(eval_freq=150, eval_episodes=2, final_episodes=3)


def tiny(seed: int = 0, steps: int = 300, **spec) -> RunSpec:
    """A grid run of GCSL-NF on point mass small enough for a test."""
    return RunSpec("gcslnf", "point_mass", seed, steps, **{**TINY, **spec})


def killed_at_point(spec: RunSpec, results: Path, monkeypatch: pytest.MonkeyPatch, point: int) -> None:
    """Run ``spec`` until its curve point ``point`` (1 is the first), where the process "dies": after the
    checkpoints of the points before it."""
    evaluate, calls = runs.evaluate, []

    def killed(*args, **kwargs):
        calls.append(1)
        if len(calls) == point:
            raise KeyboardInterrupt
        return evaluate(*args, **kwargs)

    with monkeypatch.context() as patched:
        patched.setattr(runs, "evaluate", killed)
        with pytest.raises(KeyboardInterrupt):
            run(spec, results)


def fabricated(spec: RunSpec, results: Path, name: str | None = None, **fields: Any) -> Path:
    """A finished result of ``spec``'s current configuration written without training (every metric of its row
    1.0 unless ``fields`` say otherwise), as ``<row>/<name>`` (the run's own file by default); its path."""
    current = configuration(spec)
    result = {"format": 2, "configuration": current, "configuration_hash": configuration_hash(current),
              "final": {metric: 1.0 for metric in ROWS[spec.row].metrics}, "curve": [{"steps": spec.steps, "distance": 1.0}],
              "versions": {"torch": "x"}, **fields}  # fmt: skip
    path = spec.result_file(results) if name is None else results / spec.row / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result))
    return path


def crashing_task(marker: Path) -> Callable[[RunSpec, Path], dict[str, Any]]:
    """A stand-in for ``run_or_skip`` in a Ray worker, by the spec's seed: 0 warns and finishes, 1 kills its worker
    on the first try (``marker`` remembers it) and finishes on the second, 2 kills its worker on every try, 3 raises.
    Defined in a function, so that Ray ships it by value (no worker imports the tests)."""

    def task(spec: RunSpec, results: Path) -> dict[str, Any]:
        import os
        import signal
        import warnings

        if spec.seed == 0:
            warnings.warn("rl_model_progress_150_steps.json is damaged (cut short): moved aside")
        if spec.seed == 2 or (spec.seed == 1 and not marker.exists()):
            marker.touch()
            os.kill(os.getpid(), signal.SIGKILL)
        if spec.seed == 3:
            raise ValueError("a bad run")
        return {"final": {"distance": 0.5}}

    return task


# a driver that starts a stand-in for a Ray agent and waits to be killed (the watchdog's test)
DRIVER = """
import subprocess, sys, time
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)", "ray::FakeAgent"])
print(child.pid, flush=True)
time.sleep(120)
"""


def ended(pid: int) -> bool:
    """Whether ``pid`` is gone, or a zombie waiting for its new parent to reap it."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


class RaySlowToStart:
    """Stands in for ``ray``: its first ``failures`` starts time out as Ray's do on a loaded machine."""

    def __init__(self, failures: int, error: str = "The current node timed out during startup. This could happen"):
        self.failures, self.error, self.starts, self.shutdowns = failures, error, 0, 0

    def init(self, **kwargs):
        self.starts += 1
        if self.starts <= self.failures:
            raise Exception(self.error)

    def shutdown(self):
        self.shutdowns += 1


def embed(ray: RaySlowToStart, monkeypatch: pytest.MonkeyPatch) -> None:
    """``start_ray`` with ``ray`` in place of Ray, no watchdog process, and no cluster address."""
    from gcslnf_reproduction import grid, ray_watchdog

    monkeypatch.setattr(grid, "require", lambda *_: ray)
    monkeypatch.setattr(ray_watchdog, "start_watchdog", lambda: "watchdog")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
