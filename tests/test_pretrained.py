"""The pretrained agents (``reproduction/benchmarks/pretrained.py``): one per env GCSL-NF supports, each loads without its env
and plays greedy episodes, the README lists them, and the zoo's enjoy finds them in rl-zoo3's layout."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest
import yaml

from sb3_gcslnf import ENVIRONMENTS, GCSLNF, evaluate_final_distance
from sb3_gcslnf.zoo.launcher import HYPERPARAMS

ROOT = Path(__file__).parents[1]
# every env of the package GCSL-NF supports (the zoo file's other entries are gymnasium-robotics' tasks, none pretrained)
SUPPORTED = [env_id for env_id in yaml.safe_load((HYPERPARAMS / "gcslnf.yml").read_text()) if env_id in ENVIRONMENTS]


def model_file(env_id: str) -> Path:
    name = env_id.replace("/", "-")
    return ROOT / "pretrained" / "gcslnf" / f"{name}_1" / f"{name}.zip"


@pytest.mark.parametrize("env_id", SUPPORTED)
def test_each_pretrained_agent_loads_and_plays(env_id):
    if ENVIRONMENTS[env_id].extra:
        pytest.importorskip("gymnasium_robotics")
    model = GCSLNF.load(model_file(env_id))
    finals = evaluate_final_distance(model, gym.make(env_id), n_episodes=3, seed=0)
    assert len(finals["distance"]) == 3 and (model_file(env_id).parent / model_file(env_id).stem / "config.yml").exists()
    assert all(not optimizer.state for optimizer in model._optimizers())  # weights only: no optimizer moments


def test_the_pretrained_readme_lists_every_agent():
    text = (ROOT / "pretrained" / "README.md").read_text()
    assert all(f"| `{env_id}` |" in text for env_id in SUPPORTED)


def test_the_zoo_plays_a_pretrained_agent_from_the_repository(tmp_path):
    command = [sys.executable, "-m", "sb3_gcslnf.zoo", "enjoy", "--algo", "gcslnf", "--env", "sb3_gcslnf/FourRoom-v0",
               "-f", str(ROOT / "pretrained"), "-n", "140", "--no-render"]  # fmt: skip
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "Success rate" in done.stdout
