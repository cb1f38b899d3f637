"""Pretrained GCSL-NF agents, one per environment, in rl-zoo3's folder layout under ``pretrained/``.

Each is ``python -m sb3_gcslnf.zoo train --algo gcslnf --env ENV --seed 0`` at the zoo file's settings (the
package's defaults and the grid row's budget), without checkpoints, evaluations, its replay buffer or its
optimizers' moments (``weights_only``); then 100 greedy episodes from the grid's final reset seeds give its final
distance. ``pretrained/README.md`` lists each
agent's size and final distance. Play one with

    python -m sb3_gcslnf.zoo enjoy --algo gcslnf --env sb3_gcslnf/FourRoom-v0 -f pretrained --no-render

    python reproduction/benchmarks/pretrained.py [--envs sb3_gcslnf/PointMass-v0 ...] [--retrain]

An agent already there is kept unless ``--retrain``; the README lists every agent there, written after each one.
"""

from __future__ import annotations

import argparse
import functools
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import torch as th
import yaml

from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.spec import FINAL_SEED
from sb3_gcslnf import ENVIRONMENTS, GCSLNF, evaluate_final_distance
from sb3_gcslnf.zoo.launcher import HYPERPARAMS

FOLDER = Path(__file__).resolve().parents[2] / "pretrained"
KEPT = ("args.yml", "config.yml", "command.txt")  # what rl-zoo3's enjoy reads beside the model, and how it was made


def run_folder(env_id: str) -> Path:
    return FOLDER / "gcslnf" / f"{env_id.replace('/', '-')}_1"


def model_file(env_id: str) -> Path:
    return run_folder(env_id) / f"{env_id.replace('/', '-')}.zip"


def train(env_id: str) -> None:
    """Train the agent of ``env_id`` afresh; keep the model and rl-zoo3's settings files only."""
    shutil.rmtree(run_folder(env_id), ignore_errors=True)
    command = [sys.executable, "-m", "sb3_gcslnf.zoo", "train", "--algo", "gcslnf", "--env", env_id, "--seed", "0",
               "-f", str(FOLDER), "--eval-freq", "-1", "--save-freq", "-1"]  # fmt: skip
    subprocess.run(command, check=True, capture_output=True)
    for path in run_folder(env_id).rglob("*"):
        if path.is_file() and path != model_file(env_id) and path.name not in KEPT:
            path.unlink()
    weights_only(model_file(env_id))
    without_machine_paths(run_folder(env_id))


def without_machine_paths(folder: Path) -> None:
    """rl-zoo3's settings files with paths relative to the repository and ``python`` for the interpreter."""
    for path in folder.rglob("*"):
        if path.name in KEPT:
            text = path.read_text().replace(sys.executable, "python")
            path.write_text(text.replace(f"{FOLDER.parent}/", ""))


def weights_only(path: Path) -> None:
    """Save the model at ``path`` again without its optimizers' moments: the same networks, about 40% of the size.
    SB3's ``load`` still finds every optimizer (a fresh Adam state); further training starts its moments anew."""
    model = GCSLNF.load(path)
    for name in model._get_torch_save_params()[0]:
        optimizer = functools.reduce(getattr, name.split("."), model)
        if isinstance(optimizer, th.optim.Optimizer):
            optimizer.state.clear()
    model.save(path)


def table_row(env_id: str) -> str:
    """The agent's row: env steps, file size, and its final distance and success over 100 greedy episodes."""
    model = GCSLNF.load(model_file(env_id))
    finals = evaluate_final_distance(model, gym.make(env_id), n_episodes=100, seed=FINAL_SEED)
    distances = "; ".join(f"{key} {values.mean():.3f}" for key, values in finals.items() if key != "is_success")
    size = model_file(env_id).stat().st_size / 2**20
    return f"| `{env_id}` | {model.num_timesteps} | {size:.1f} MB | {distances} | {finals['is_success'].mean():.2f} |"


def write_readme(rows: list[str]) -> str:
    text = "\n".join([
        "# Pretrained GCSL-NF agents", "",
        "One agent per environment, in rl-zoo3's layout (`gcslnf/<env>_1/<env>.zip` with its `config.yml`), trained by "
        "`python reproduction/benchmarks/pretrained.py` (seed 0, the zoo file's settings: "
        "the package's defaults and the grid row's "
        f"budget). Final distance and success over 100 greedy episodes from reset seed {FINAL_SEED}; {versions_line()}.",
        "", "    python -m sb3_gcslnf.zoo enjoy --algo gcslnf --env sb3_gcslnf/FourRoom-v0 -f pretrained --no-render", "",
        "| env | env steps | size | final distance | success |", "|---|---|---|---|---|", *rows, ""])  # fmt: skip
    (FOLDER / "README.md").write_text(text)
    return text


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    # every env of the package GCSL-NF supports (the zoo file's other entries are gymnasium-robotics' tasks)
    supported = [env_id for env_id in yaml.safe_load((HYPERPARAMS / "gcslnf.yml").read_text()) if env_id in ENVIRONMENTS]
    parser.add_argument("--envs", nargs="+", choices=supported, default=supported)
    parser.add_argument("--retrain", action="store_true", help="train afresh an agent that is already there")
    args = parser.parse_args()
    rows = {env_id: table_row(env_id) for env_id in supported if env_id not in args.envs and model_file(env_id).exists()}
    for env_id in args.envs:
        if args.retrain or not model_file(env_id).exists():
            train(env_id)
        rows[env_id] = table_row(env_id)
        print(rows[env_id], flush=True)
        text = write_readme([rows[other] for other in supported if other in rows])
    print(text)


if __name__ == "__main__":
    main()
