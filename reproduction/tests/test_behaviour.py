"""Behaviour in the hash: every env's and algorithm's fingerprint is the one recorded for its version, a change of an
env's code moves its fingerprint, and a bumped version makes the runs of that env stale."""

from __future__ import annotations

import pytest

from gcslnf_reproduction import behaviour
from gcslnf_reproduction.identity import configuration, configuration_hash
from gcslnf_reproduction.spec import RunSpec
from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS
from sb3_gcslnf.envs import point_mass

RECORDED = behaviour.recorded()
BUMP = "bump its version in behaviour.py (its runs become stale) and record: python -m gcslnf_reproduction.behaviour --record"


@pytest.mark.parametrize("env_id", ENVIRONMENTS)
def test_every_env_behaves_as_recorded_for_its_version(env_id):
    if ENVIRONMENTS[env_id].extra:
        pytest.importorskip("gymnasium_robotics")
    version = str(behaviour.ENV_VERSIONS[env_id])
    assert behaviour.env_fingerprint(env_id) == RECORDED["envs"][env_id][version], f"{env_id} behaves otherwise: {BUMP}"


@pytest.mark.parametrize("name", ALGORITHMS)
def test_every_algorithm_behaves_as_recorded_for_its_version(name):
    version = str(behaviour.ALGORITHM_VERSIONS[name])
    assert behaviour.algorithm_fingerprint(name) == RECORDED["algorithms"][name][version], f"{name} learns otherwise: {BUMP}"


def test_tripling_the_point_mass_moves_moves_its_fingerprint_and_a_bumped_version_makes_its_cells_stale(monkeypatch):
    before = behaviour.env_fingerprint("sb3_gcslnf/PointMass-v0")
    monkeypatch.setattr(point_mass, "MOVES", 3 * point_mass.MOVES)
    assert behaviour.env_fingerprint("sb3_gcslnf/PointMass-v0") != before
    spec = RunSpec("gcslnf", "point_mass", 0, 300)
    current = configuration_hash(configuration(spec))
    monkeypatch.setitem(behaviour.ENV_VERSIONS, "sb3_gcslnf/PointMass-v0", 2)
    assert configuration_hash(configuration(spec)) != current  # the committed point-mass cells would read as stale
    assert (configuration(spec)["env_behaviour"], configuration(spec)["algorithm_behaviour"]) == (2, 1)
