"""Does GCSL's mixture of hindsight goals drown the one-move signal on LiDAR? Offline GCSL on random episodes.

One-step inverse dynamics is learnt perfectly from LiDAR scans (``lidar_inverse_dynamics.py``), yet GCSL reaches a
goal one move away less often than the random policy (``lidar_goal_horizon.py``). GCSL trains on the same
(scan, goal scan) -> action rows, but with goals drawn at every offset of the rest of the episode, where the
action that was taken is only one of many that lead there. This probe plays ``--episodes`` uniformly random
episodes of a reading (reset seeds 0, 1, ...), makes one hindsight row per transition with GCSL's offset
distribution (``--offsets``: ``next`` = 1 only, ``uniform`` = U{1..T-t} as GCSL's default, ``geometric09`` =
0.9^(k-1) truncated to the episode), trains the paper's [400, 300] SiLU network by cross-entropy on the rows of 90%
of the episodes (``--steps`` Adam steps of 256, learning rate 1e-3) and reports, on the held-out episodes, the
accuracy on their offset-1 rows whose scan changed (where one action is right) and on their rows of each offset;
then the network drives 100 episodes greedily from the grid's curve seeds, beside the stay policy.

    python reproduction/benchmarks/probes/lidar_hindsight_mixture.py [--offsets uniform] [--episodes 1000 --steps 5000]

Writes reproduction/benchmarks/results/lidar_hindsight_mixture/<reading>__<offsets>__<episodes>.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch as th

from gcslnf_reproduction.instruments.cloning import goal_conditioned_policy, predicted_actions, train_classifier
from gcslnf_reproduction.instruments.rollout import play_episodes, run_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.readings import READINGS
from gcslnf_reproduction.spec import CURVE_SEED
from sb3_gcslnf import configure_torch_for_small_networks
from sb3_gcslnf.envs.lidar_nav import STAY

RESULTS = Path(__file__).parents[1] / "results" / "lidar_hindsight_mixture"
OFFSETS = ("next", "uniform", "geometric09")
BANDS = ((1, 1), (2, 3), (4, 7), (8, 15), (16, 50))  # offset ranges of the per-offset accuracy


def episodes(reading: str, count: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The scans s_0..s_T and actions a_0..a_{T-1} of ``count`` random episodes."""
    played = []
    for steps in play_episodes("sb3_gcslnf/LidarNav-v0", None, count, 0, **READINGS["lidar"][reading]):
        scans = [steps[0].observation["observation"], *(step.next_observation["observation"] for step in steps)]
        played.append((np.array(scans, dtype=np.float32), np.array([int(step.action) for step in steps])))
    return played


def offset(remaining: int, offsets: str, rng: np.random.Generator) -> int:
    """A hindsight goal's offset k in {1..remaining}, drawn as ``offsets`` says."""
    if offsets == "next":
        return 1
    if offsets == "uniform":
        return int(rng.integers(1, remaining + 1))
    weights = 0.9 ** np.arange(remaining)
    return int(rng.choice(remaining, p=weights / weights.sum())) + 1


def rows(played, offsets: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One hindsight row per transition: (scan, goal scan), the action taken, the offset."""
    inputs, actions, ks = [], [], []
    for scans, taken in played:
        for t, action in enumerate(taken):
            k = offset(len(taken) - t, offsets, rng)
            inputs.append(np.concatenate([scans[t], scans[t + k]]))
            actions.append(action)
            ks.append(k)
    return np.array(inputs, dtype=np.float32), np.array(actions), np.array(ks)


def one_move_rows(played) -> tuple[np.ndarray, np.ndarray]:
    """The offset-1 rows whose scan changed (a refused move and stay leave it, and then no action is right)."""
    inputs, actions = [], []
    for scans, taken in played:
        for t, action in enumerate(taken):
            if not np.array_equal(scans[t], scans[t + 1]):
                inputs.append(np.concatenate([scans[t], scans[t + 1]]))
                actions.append(action)
    return np.array(inputs, dtype=np.float32), np.array(actions)


def accuracy(net: th.nn.Module, inputs: np.ndarray, actions: np.ndarray) -> float:
    return float((predicted_actions(net, inputs) == actions).mean())


def drives(net: th.nn.Module | None, reading: str) -> str:
    """Final position / orientation distance of 100 greedy episodes of ``net`` (None: the stay policy)."""
    policy = goal_conditioned_policy(net) if net else lambda env, obs: STAY
    finals = run_episodes("sb3_gcslnf/LidarNav-v0", policy, 100, CURVE_SEED, **READINGS["lidar"][reading])
    return f"{finals['position_distance'].mean():.3f} / {finals['orientation_distance'].mean():.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", default="default", choices=list(READINGS["lidar"]))
    parser.add_argument("--offsets", default="uniform", choices=OFFSETS)
    parser.add_argument("--episodes", type=int, default=1_000)
    parser.add_argument("--steps", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    played = episodes(args.variant, args.episodes)
    split = int(0.9 * len(played))
    rng = np.random.default_rng(args.seed)
    inputs, actions, _ = rows(played[:split], args.offsets, rng)
    net = train_classifier(inputs, actions, args.steps, args.seed)
    one_move = accuracy(net, *one_move_rows(played[split:]))
    held_inputs, held_actions, held_ks = rows(played[split:], "uniform", rng)
    bands = [accuracy(net, held_inputs[mask], held_actions[mask]) if (mask := (held_ks >= lo) & (held_ks <= hi)).any()
             else float("nan") for lo, hi in BANDS]  # fmt: skip
    names = [f"k = {lo}" if lo == hi else f"k = {lo}-{hi}" for lo, hi in BANDS]
    text = "\n".join([
        "# Offline GCSL on random LiDAR episodes: the one-move signal in the hindsight mixture", "",
        f"`python reproduction/benchmarks/probes/lidar_hindsight_mixture.py --variant {args.variant} --offsets {args.offsets} "
        f"--episodes {args.episodes} --steps {args.steps} --seed {args.seed}`: {len(actions)} training rows from "
        f"{split} episodes; held-out accuracy on {len(played) - split} episodes' offset-1 rows whose scan changed, and "
        "on their rows of each offset (uniform offsets, the action taken as the label; chance about 0.2).", "",
        versions_line(), "",
        "| reading | training offsets | one move, scan changed | " + " | ".join(names) + " | drives to | stay |",
        "|---|---|---|" + "---|" * (len(names) + 2),
        f"| {args.variant} | {args.offsets} | {one_move:.3f} | " + " | ".join(f"{value:.3f}" for value in bands)
        + f" | {drives(net, args.variant)} | {drives(None, args.variant)} |", "",
        "Drives to / stay: final position / orientation distance of 100 greedy episodes (reset seed "
        f"{CURVE_SEED} on).", ""])  # fmt: skip
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{args.variant}__{args.offsets}__{args.episodes}.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
