import os

import pytest

from sb3_gcslnf import configure_torch_for_small_networks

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
