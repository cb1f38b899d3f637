"""What every test folder shares: the ``--runslow`` option, one torch thread, the toy algorithm's registry entry."""

import functools
import os

import pytest

from sb3_gcslnf import ALGORITHMS, AlgorithmEntry, configure_torch_for_small_networks
from tests.algorithm_checks import ToyGCSL

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # human-mode envs draw into an invisible window

configure_torch_for_small_networks(1)  # as the examples and benchmarks do; models never set it themselves


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="also run the slow learning checks")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--runslow"):
        return
    skip_slow = pytest.mark.skip(reason="slow learning check: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip_slow)


@pytest.fixture
def toy(monkeypatch):
    """``ToyGCSL`` registered by one entry of ``ALGORITHMS``, for this test only."""
    entry = AlgorithmEntry(
        "toy", "Toy", ToyGCSL, functools.partial(ToyGCSL, "MultiInputPolicy"), ToyGCSL.supported_action_spaces()
    )
    monkeypatch.setitem(ALGORITHMS, "toy", entry)
    return entry
