"""Small grid runs for the tests: a tiny one, and one that "dies" part-way, for the tests of resuming."""

from __future__ import annotations

from pathlib import Path

import pytest

from gcslnf_reproduction import runs
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec


def killed_after_the_first_checkpoint(spec: RunSpec, results: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run ``spec`` until its second curve point, where the process "dies" (after its first checkpoint)."""
    evaluate, calls = runs.evaluate, []

    def killed_at_the_second_point(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return evaluate(*args, **kwargs)

    with monkeypatch.context() as patched:
        patched.setattr(runs, "evaluate", killed_at_the_second_point)
        with pytest.raises(KeyboardInterrupt):
            run(spec, results)


TINY = dict(eval_freq=150, eval_episodes=2, final_episodes=3)


def tiny(seed: int = 0, steps: int = 300, **spec) -> RunSpec:
    """A grid run of GCSL-NF on point mass small enough for a test."""
    return RunSpec("gcslnf", "point_mass", seed, steps, **{**TINY, **spec})
