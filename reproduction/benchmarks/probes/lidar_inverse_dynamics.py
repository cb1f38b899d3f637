"""Can the paper's network tell which move turned one LiDAR scan into another? One-step inverse dynamics.

The LiDAR agents end at the stay level even for goals one move away (``lidar_goal_horizon.py``). GCSL's hindsight
pairs of offset 1 are this classification: (scan, next scan) -> the action between them. This probe collects
``--transitions`` uniformly random transitions (episodes from reset seeds 0, 1, ...) of a reading, keeps those in
which the scan changed (a refused move or stay leaves it as it was, and no label is then right), trains the
paper's [400, 300] SiLU network by cross-entropy on 90% of them (``--steps`` Adam steps of 256, learning rate
1e-3) and reports the held-out accuracy per action, the chance level being the largest action's share.

    python reproduction/benchmarks/probes/lidar_inverse_dynamics.py [--variant default] [--transitions 50000 --steps 5000]

Writes reproduction/benchmarks/results/lidar_inverse_dynamics.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.cloning import predicted_actions, train_classifier
from gcslnf_reproduction.instruments.rollout import play_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.readings import READINGS
from sb3_gcslnf import configure_torch_for_small_networks

RESULTS = Path(__file__).parents[1] / "results" / "lidar_inverse_dynamics.md"
ACTIONS = ("forward", "backward", "turn right", "turn left")


def transitions(reading: str, count: int) -> tuple[np.ndarray, np.ndarray]:
    """(scan, next scan) and the action of ``count`` random transitions whose scan changed."""
    inputs, actions = [], []
    for steps in play_episodes("sb3_gcslnf/LidarNav-v0", None, None, 0, **READINGS["lidar"][reading]):
        for step in steps:
            scan, following = step.observation["observation"], step.next_observation["observation"]
            if not np.array_equal(scan, following):
                inputs.append(np.concatenate([scan, following]))
                actions.append(int(step.action))
        if len(actions) >= count:
            return np.array(inputs[:count], dtype=np.float32), np.array(actions[:count])
    raise AssertionError("play_episodes without end stopped")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", default="default", choices=list(READINGS["lidar"]))
    parser.add_argument("--transitions", type=int, default=50_000)
    parser.add_argument("--steps", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    inputs, actions = transitions(args.variant, args.transitions)
    split = int(0.9 * len(actions))
    net = train_classifier(inputs[:split], actions[:split], args.steps, args.seed)
    held_out = actions[split:]
    right = predicted_actions(net, inputs[split:]) == held_out
    cells = [f"{right[held_out == a].mean():.3f}" for a in range(len(ACTIONS))]
    chance = np.bincount(held_out, minlength=len(ACTIONS)).max() / len(held_out)
    text = "\n".join([
        "# One-step inverse dynamics on LiDAR scans", "",
        f"`python reproduction/benchmarks/probes/lidar_inverse_dynamics.py --variant {args.variant} --transitions "
        f"{args.transitions} --steps {args.steps} --seed {args.seed}`: random transitions whose scan changed, 90% to "
        f"train; held-out accuracy ({len(held_out)} transitions).", "", versions_line(), "",
        "| reading | all | " + " | ".join(ACTIONS) + " | chance |", "|---|---|" + "---|" * (len(ACTIONS) + 1),
        f"| {args.variant} | {right.mean():.3f} | " + " | ".join(cells) + f" | {chance:.3f} |", ""])  # fmt: skip
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
