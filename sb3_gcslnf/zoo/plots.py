"""``python -m sb3_gcslnf.zoo plot``: the learning curves of rl-zoo3 runs by the paper's metric, the greedy final
distance to the goal that ``FinalDistanceEvalCallback`` writes to each run's ``evaluations.npz``."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sb3_gcslnf.extras import require


def run_folders(folder: Path, algo: str, env_id: str) -> list[Path]:
    """rl-zoo3's folders of the runs of ``algo`` on ``env_id`` under ``folder`` (``<algo>/<env id>_<n>``)."""
    name = env_id.replace("/", "-")
    return sorted(path for path in (folder / algo).glob(f"{name}_*") if (path / "evaluations.npz").exists())


def curves(folders: list[Path]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(timesteps, mean final distance) of each run."""
    found = []
    for path in folders:
        with np.load(path / "evaluations.npz") as data:
            if "final_distance" not in data:
                raise ValueError(f"{path / 'evaluations.npz'} has no final_distance: train with python -m sb3_gcslnf.zoo")
            found.append((data["timesteps"], data["final_distance"].mean(axis=1)))
    return found


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(prog="python -m sb3_gcslnf.zoo plot", description=__doc__.splitlines()[0])
    parser.add_argument("--algo", required=True)
    parser.add_argument("--env", required=True)
    parser.add_argument("-f", "--folder", type=Path, default=Path("logs"))
    parser.add_argument("-o", "--out", type=Path, help="default: <folder>/<algo>_<env>_final_distance.png")
    args = parser.parse_args(argv)
    folders = run_folders(args.folder, args.algo, args.env)
    if not folders:
        raise SystemExit(f"no run of {args.algo} on {args.env} with evaluations under {args.folder}")
    pyplot = require("matplotlib.pyplot", "zoo")
    figure, axis = pyplot.subplots(figsize=(5, 3.6))
    for path, (steps, distance) in zip(folders, curves(folders), strict=True):
        axis.plot(steps, distance, label=path.name)
        print(f"{path.name}: final distance {distance[-1]:.3f} at {steps[-1]} steps (best {distance.min():.3f})")
    axis.set(title=f"{args.algo} on {args.env}", xlabel="env steps", ylabel="greedy final distance")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    out = args.out or args.folder / f"{args.algo}_{args.env.replace('/', '-')}_final_distance.png"
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    print(f"wrote {out}")
    return out
