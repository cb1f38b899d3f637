"""The process-wide torch settings that suit this package's small networks, applied only when asked for."""

from __future__ import annotations

import torch as th


def configure_torch_for_small_networks(threads: int = 1) -> None:
    """Set torch, for the whole process, to ``threads`` intra-op threads (more do not help [400, 300] MLPs
    at batch 256) and to flush denormal floats to zero (saturated logistic outputs otherwise make backward
    passes several times slower). Building a model never calls this; the examples, benchmarks, the zoo
    launcher and the experiment grid do, once per process."""
    th.set_num_threads(threads)
    th.set_flush_denormal(True)
