"""Behaviour in the configuration hash: a version per env and per algorithm, and the fingerprints that tell when a
change of code changed what a run does.

A result's configuration records the resolved arguments of everything a run builds, but not the code behind them:
tripling the point mass's moves would leave every old result current. So each env and each algorithm has a
behaviour version, which the configuration holds (``env_behaviour``, ``algorithm_behaviour``) and the hash
includes; version 1 is neutral (``identity.NEUTRAL_SETTINGS``), so the runs made before the versions existed stay
current. Its fingerprint is a
hash of what it does in a short fixed-seed run (an env: 200 random steps from reset seed 0; an algorithm: a few
hundred steps of small networks on point mass or the car, its parameters and greedy actions after), recorded in
``behaviour.json`` for its version. ``reproduction/tests/test_behaviour.py`` fails when a fingerprint moves: then
either the change was meant to keep behaviour (and is wrong), or the version must be bumped, which makes the runs of
that env or algorithm stale, and the new fingerprint recorded:

    python -m gcslnf_reproduction.behaviour            # prints each fingerprint beside the recorded one
    python -m gcslnf_reproduction.behaviour --record   # records them for the current versions
"""

from __future__ import annotations

import argparse
import hashlib
import json
import struct
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS, configure_torch_for_small_networks

FINGERPRINTS = Path(__file__).with_name("behaviour.json")
#: the behaviour version of each env and algorithm: bump one where its fingerprint moved on purpose
ENV_VERSIONS: dict[str, int] = {env_id: 1 for env_id in ENVIRONMENTS}
ALGORITHM_VERSIONS: dict[str, int] = {name: 1 for name in ALGORITHMS}
ENV_STEPS, TRAINING_STEPS = 200, 300
# the key that rl-zoo3, once imported, adds to the info of every step of Gymnasium's TimeLimit: not the env's own
FOREIGN_INFO_KEY = "TimeLimit.truncated"
SMALL: dict[str, Any] = {"batch_size": 32, "policy_kwargs": {"net_arch": [32, 32]}}
SMALL_EXTRA: dict[str, dict[str, Any]] = {  # what each needs to train within a few hundred steps
    "gcslnf": {"distance_kwargs": {"net_arch": [32, 32]}},
    "gcsl": {"random_episodes": 2},
    "wgcsl": {"random_episodes": 2},
    "crl": {"policy_kwargs": {"net_arch": [32, 32], "representation_dim": 8}},
    "her_dqn_tuned": {"buffer_size": 10_000, "learning_starts": 100},
    "her_tqc": {"buffer_size": 10_000, "learning_starts": 100},
    "her_ddpg": {"learning_starts": 100},
    "her_dqn_learned": {"replay_buffer_kwargs": {"distance_kwargs": {"net_arch": [32, 32]}}},
    "her_ddpg_learned": {"learning_starts": 100, "replay_buffer_kwargs": {"distance_kwargs": {"net_arch": [32, 32]}}},
}


def feed(digest: Any, value: Any) -> None:
    """Add ``value`` to ``digest`` canonically: type-tagged, dict keys sorted, floats to 6 significant digits (what
    a run does, not the last bits of its arithmetic)."""
    if isinstance(value, dict):
        for key in sorted(value):
            digest.update(f"k{key}".encode())
            feed(digest, value[key])
    elif isinstance(value, (list, tuple)):
        digest.update(f"[{len(value)}".encode())
        for item in value:
            feed(digest, item)
    elif isinstance(value, (np.ndarray, th.Tensor)):
        array = np.asarray(value.detach().cpu() if isinstance(value, th.Tensor) else value, dtype=np.float64)
        digest.update(f"a{array.shape}".encode() + np.char.mod("%.6g", array.ravel()).tobytes())
    elif isinstance(value, (bool, np.bool_, int, np.integer, str)) or value is None:
        digest.update(f"{type(value).__name__}{value}".encode())
    else:
        digest.update(b"f" + struct.pack("<d", float(f"{float(value):.6g}")))


def env_fingerprint(env_id: str) -> str:
    """The hash of 200 uniformly random steps (actions seeded 0) from reset seed 0, resets included, the info of
    each step without ``FOREIGN_INFO_KEY``."""
    digest = hashlib.sha256()
    env = gym.make(env_id)
    env.action_space.seed(0)
    feed(digest, env.reset(seed=0))
    for _ in range(ENV_STEPS):
        step = env.step(env.action_space.sample())
        step[4].pop(FOREIGN_INFO_KEY, None)
        feed(digest, step)
        if step[2] or step[3]:
            feed(digest, env.reset())
    env.close()
    return digest.hexdigest()[:16]


def algorithm_fingerprint(name: str) -> str:
    """The hash of the parameters and the greedy actions on 20 fixed observations after ``TRAINING_STEPS`` steps of
    small networks, seed 0, on point mass (Discrete) or the car point mass (Box)."""
    entry = ALGORITHMS[name]
    env_id = "sb3_gcslnf/PointMass-v0" if entry.supports(gym.spaces.Discrete(5)) else "sb3_gcslnf/CarPointMass-v0"
    env = gym.make(env_id, **entry.env_kwargs)
    kwargs = {**SMALL, **SMALL_EXTRA.get(name, {})}
    kwargs["policy_kwargs"] = {**SMALL["policy_kwargs"], **SMALL_EXTRA.get(name, {}).get("policy_kwargs", {})}
    model = entry.make(env, seed=0, **kwargs).learn(TRAINING_STEPS)
    digest = hashlib.sha256()
    feed(digest, model.get_parameters())
    observations = [env.reset(seed=seed)[0] for seed in range(20)]
    batch = {key: np.stack([observation[key] for observation in observations]) for key in observations[0]}
    feed(digest, model.predict(batch, deterministic=True)[0])
    return digest.hexdigest()[:16]


def fingerprints() -> dict[str, dict[str, str]]:
    """Every env's and algorithm's fingerprint now."""
    configure_torch_for_small_networks(1)
    return {"envs": {env_id: env_fingerprint(env_id) for env_id in ENVIRONMENTS},
            "algorithms": {name: algorithm_fingerprint(name) for name in ALGORITHMS}}  # fmt: skip


def recorded() -> dict[str, dict[str, dict[str, str]]]:
    """kind ("envs" / "algorithms") -> name -> version (as text) -> its recorded fingerprint."""
    return json.loads(FINGERPRINTS.read_text()) if FINGERPRINTS.exists() else {"envs": {}, "algorithms": {}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true", help="record the fingerprints for the current versions")
    args = parser.parse_args()
    found, kept = fingerprints(), recorded()
    for kind, versions in (("envs", ENV_VERSIONS), ("algorithms", ALGORITHM_VERSIONS)):
        for name, fingerprint in found[kind].items():
            version = str(versions[name])
            before = kept[kind].get(name, {}).get(version)
            print(f"{kind} {name} version {version}: {fingerprint} (recorded: {before})")
            if args.record:
                kept[kind].setdefault(name, {})[version] = fingerprint
    if args.record:
        FINGERPRINTS.write_text(json.dumps(kept, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
