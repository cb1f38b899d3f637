"""Section 6 of the paper: which feedback matters (figure 7), the learned distance and its rivals (figures 8, 9),
and the distance learned with the policy against one learned from random or scripted trajectories (figure 10).

    python reproduction/benchmarks/section6.py figures     # figures 7, 8, 9 from the runs in
    reproduction/benchmarks/results/section6
    python reproduction/benchmarks/section6.py figure10    # trains p_phi on random and scripted trajectories, draws figure 10

The runs come from the harness: ``python reproduction/benchmarks/sweep.py --algo gcslnf --rows obstacle --variants default
positive_only original_only --results reproduction/benchmarks/results/section6`` (figure 7) and ``... --rows four_room lidar
--variants default simclr_tt successor --keep-models`` (figures 8, 9). Each picture goes to ``docs/`` and its
numbers (Spearman's correlation of 1 - p with the shortest path on four-room, over random pairs and over local
pairs) to
``reproduction/benchmarks/results/section6/figures.json``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from types import SimpleNamespace

import gymnasium as gym
import matplotlib
import numpy as np
import torch as th

from gcslnf_reproduction.curves import plot_curves
from gcslnf_reproduction.instruments.distance_ranks import rank_correlations
from gcslnf_reproduction.instruments.heatmaps import plot_proximity_map
from gcslnf_reproduction.instruments.rollout import play_episodes
from gcslnf_reproduction.report import load_results
from gcslnf_reproduction.spec import CURVE_SEED
from sb3_gcslnf import GCSLNF, configure_torch_for_small_networks
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.torch_layers import minimise
from sb3_gcslnf.distances import LearnedDistance
from sb3_gcslnf.envs import ENVIRONMENTS

matplotlib.use("Agg")
from matplotlib import pyplot as plt

ROOT = Path(__file__).resolve().parents[2]  # the repository
RESULTS, DOCS = ROOT / "reproduction" / "benchmarks" / "results" / "section6", ROOT / "docs"
FOUR_ROOM, LIDAR = "sb3_gcslnf/FourRoom-v0", "sb3_gcslnf/LidarNav-v0"
REFERENCES = {FOUR_ROOM: (-0.6, -0.6), LIDAR: (100.0, 90.0)}  # the marked reference state of each heatmap


def heatmap_grid(panels: list[tuple[str, object, str, object]], path: Path, columns: int) -> dict[str, dict]:
    """Heatmaps (title, model with a ``distance``, env id, reference) on one figure; their Spearman numbers on four-room."""
    rows = -(-len(panels) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(4.4 * columns, 4 * rows), squeeze=False)
    numbers = {}
    for axis, (title, model, env_id, reference) in zip(axes.ravel(), panels, strict=False):
        plot_proximity_map(model, gym.make(env_id).unwrapped, reference, ax=axis, resolution=60, **heading(env_id))
        if env_id == FOUR_ROOM:
            numbers[title] = rank_correlations(model.distance, FOUR_ROOM, seed=CURVE_SEED)
            title = f"{title}\nSpearman {numbers[title]['all pairs']:.2f}, local {numbers[title]['local']:.2f}"
        axis.set_title(title, fontsize=9)
    for axis in axes.ravel()[len(panels) :]:
        axis.axis("off")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return numbers


def heading(env_id: str) -> dict[str, int]:
    return {"heading_index": 0} if env_id == LIDAR else {}


def figures() -> dict:
    """Figures 7, 8 and 9 from the section 6 runs (seed 0 for the heatmaps)."""
    results = RESULTS / "gcslnf"
    feedback = {
        "gcslnf": "both",
        "gcslnf-positive_only": "relabelled goals only",
        "gcslnf-original_only": "original goals only",
    }
    loaded = load_results(results)
    plot_curves(loaded, "obstacle", feedback, {"distance": "final distance"}, DOCS / "figure7_feedback.png")
    both = {"gcslnf": "both"}  # the paper's bottom panel: the share of L_o in GCSL-NF's loss
    plot_curves(loaded, "obstacle", both, {"train/original_fraction": "L_o / (L_o + L+)"}, DOCS / "figure7_fraction.png")
    distances = {"gcslnf": "learned p_phi", "gcslnf-simclr_tt": "SimCLR-TT", "gcslnf-successor": "successor"}
    for row in ("four_room", "lidar"):
        plot_curves(loaded, row, distances, {"distance": "final distance"}, DOCS / f"figure9_{row}.png")
    panels = []
    for row, env_id in (("four_room", FOUR_ROOM), ("lidar", LIDAR)):
        for label, name in distances.items():
            path = results / row / f"{row}__{label}__seed0.zip"
            if path.exists():
                panels.append((f"{row}: {name}", GCSLNF.load(path), env_id, REFERENCES[env_id]))
    return {"figure8_spearman": heatmap_grid(panels, DOCS / "figure8_distances.png", columns=3) if panels else {}}


def collect(policy: str, transitions: int, seed: int) -> EpisodeReplayBuffer:
    """A buffer of four-room episodes of a random policy or the scripted one (``through_the_doors``)."""
    env = gym.make(FOUR_ROOM)
    buffer = EpisodeReplayBuffer(transitions + 100, env.observation_space, env.action_space, device="cpu")
    scripted = None if policy == "random" else ENVIRONMENTS[FOUR_ROOM].scripted_policy
    for steps in play_episodes(FOUR_ROOM, scripted, None, seed):
        for step in steps:
            done = step.terminated or step.truncated
            buffer.add(*({k: v[None] for k, v in o.items()} for o in (step.observation, step.next_observation)),
                       np.array([[step.action]]), np.array([step.reward]), np.array([done]),
                       [{"TimeLimit.truncated": step.truncated}])  # fmt: skip
        if buffer.pos >= transitions:
            return buffer
    raise AssertionError("play_episodes without an end ended")


def train_distance(buffer: EpisodeReplayBuffer, threshold: int, steps: int, seed: int) -> LearnedDistance:
    """p_phi trained on the buffer alone, ``steps`` gradient steps of 256 pairs (as in GCSL-NF)."""
    th.manual_seed(seed)
    np.random.seed(seed)
    distance = LearnedDistance(2, lambda _: 1e-3, threshold=threshold)
    for _ in range(steps):
        minimise(distance.loss(distance.sample(buffer, 256)), [distance.optimizer])
    return distance


def figure10(steps: int, seed: int) -> dict:
    """p_phi learned with the policy (GCSL-NF runs kept by the sweeps), on random and on scripted trajectories,
    n = 5 and n = 25, on four-room."""
    sweeps = ROOT / "reproduction" / "benchmarks" / "results" / "sweeps" / "gcslnf" / "four_room"
    with_policy = {5: RESULTS / "gcslnf" / "four_room" / "four_room__gcslnf__seed0.zip",
                   25: sweeps / "four_room__gcslnf-threshold25__seed0.zip"}  # fmt: skip
    buffers = {policy: collect(policy, steps, seed) for policy in ("random", "scripted")}
    panels = []
    for threshold in (5, 25):
        if with_policy[threshold].exists():
            panels.append(
                (f"with the policy, n = {threshold}", GCSLNF.load(with_policy[threshold]), FOUR_ROOM, REFERENCES[FOUR_ROOM])
            )
        for policy, buffer in buffers.items():
            model = SimpleNamespace(distance=train_distance(buffer, threshold, steps, seed), device=th.device("cpu"))
            panels.append((f"{policy} trajectories, n = {threshold}", model, FOUR_ROOM, REFERENCES[FOUR_ROOM]))
    return {"figure10_spearman": heatmap_grid(panels, DOCS / "figure10_four_room.png", columns=len(panels) // 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["figures", "figure10"])
    parser.add_argument("--steps", type=int, default=30_000, help="figure 10: transitions and gradient steps of p_phi")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    numbers = figures() if args.what == "figures" else figure10(args.steps, args.seed)
    path = RESULTS / "figures.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    saved = json.loads(path.read_text()) if path.exists() else {}
    path.write_text(json.dumps({**saved, **numbers}, indent=2))
    print(json.dumps(numbers, indent=2))


if __name__ == "__main__":
    main()
