"""Every constructor parameter of the package's algorithms, policies and distances is documented (``:param:``)."""

from __future__ import annotations

import inspect
import re

import pytest

from sb3_gcslnf import ALGORITHMS, DISTANCES
from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm
from sb3_gcslnf.common.policies import GoalConditionedPolicy
from sb3_gcslnf.distances import GoalDistance

PACKAGE_ALGORITHMS = [
    entry.model_class for entry in ALGORITHMS.values() if issubclass(entry.model_class, GoalConditionedAlgorithm)
]
POLICIES = sorted(
    {policy for algorithm in PACKAGE_ALGORITHMS for policy in algorithm.policy_aliases["MultiInputPolicy"].policies.values()},
    key=lambda cls: cls.__name__,
)
DOCUMENTED = [*PACKAGE_ALGORITHMS, *POLICIES, GoalConditionedPolicy, GoalDistance, *DISTANCES.values()]


def documented_names(cls: type) -> set[str]:
    """Names after ``:param`` in the class docstring; ``:param a, b:`` documents both."""
    names = set()
    for group in re.findall(r":param ([\w, ]+):", inspect.getdoc(cls) or ""):
        names.update(name.strip() for name in group.split(","))
    return names


@pytest.mark.parametrize("cls", DOCUMENTED, ids=lambda cls: cls.__name__)
def test_every_constructor_parameter_is_documented(cls):
    parameters = [name for name in inspect.signature(cls.__init__).parameters if name != "self"]
    assert parameters, cls
    missing = set(parameters) - documented_names(cls)
    assert not missing, f"{cls.__name__} does not document {sorted(missing)}"


def test_every_package_algorithm_and_its_policies_are_checked():
    assert {cls.__name__ for cls in PACKAGE_ALGORITHMS} == {"GCSLNF", "GCSL", "WGCSL", "HerA2C", "ContrastiveRL"}
    assert len(POLICIES) == 8  # GCSL-NF 2, GCSL 2, W-GCSL 1, HER A2C 1, CGCRL 2
