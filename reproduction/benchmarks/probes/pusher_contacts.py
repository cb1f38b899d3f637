"""Does GCSL-NF touch the puck? The share of collected pusher episodes in which the puck moved, over training.

Trains GCSL-NF with its defaults on the pusher (``--steps``, ``--seed``). After every ``--every`` env steps it
reads the episodes collected in that block from the replay buffer and reports the share whose puck ended more
than 0.01 and more than 0.1 from where it started, and the mean displacement; the same for 200 episodes of the
random policy (reset seeds 0..199). Hindsight goals can only teach pushing from episodes in which the puck moved.

    python reproduction/benchmarks/probes/pusher_contacts.py --steps 15000 --every 5000 --seed 0

Writes reproduction/benchmarks/results/pusher_contacts.{md,json}.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from gcslnf_reproduction.instruments.rollout import play_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from sb3_gcslnf import GCSLNF, configure_torch_for_small_networks
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer

ENV = "sb3_gcslnf/Pusher-v0"
RESULTS = Path(__file__).parents[1] / "results" / "pusher_contacts"


def displacements_summary(moved: np.ndarray) -> dict[str, float]:
    return {"episodes": len(moved), "moved_001": float(np.mean(moved > 0.01)), "moved_01": float(np.mean(moved > 0.1)),
            "mean_displacement": float(moved.mean())}  # fmt: skip


def table_row(label: str, summary: dict[str, float]) -> str:
    return (f"| {label} | {summary['episodes']} | {summary['moved_001']:.2f} | {summary['moved_01']:.2f} | "
            f"{summary['mean_displacement']:.3f} |")  # fmt: skip


def puck_displacements(buffer: EpisodeReplayBuffer, since: int) -> np.ndarray:
    """How far the puck ended from its start, per finished episode that began at buffer position >= ``since``."""
    firsts = buffer.episode_firsts()  # flat index = position, one env column
    starts = firsts[firsts >= since]
    ends = starts + buffer.episode_length[starts, 0] - 1
    start_puck = buffer.observations["observation"][starts, 0, 2:]
    return np.linalg.norm(buffer.next_observations["observation"][ends, 0, 2:] - start_puck, axis=1)


def random_policy_displacements(episodes: int = 200) -> np.ndarray:
    return np.array(
        [
            np.linalg.norm(steps[-1].next_observation["observation"][2:] - steps[0].observation["observation"][2:])
            for steps in play_episodes(ENV, None, episodes, 0)
        ]
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=15_000)
    parser.add_argument("--every", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    model = GCSLNF("MultiInputPolicy", ENV, seed=args.seed)
    blocks = {}
    while model.num_timesteps < args.steps:
        since = model.replay_buffer.pos if model.replay_buffer is not None else 0
        model.learn(args.every, reset_num_timesteps=False)
        blocks[model.num_timesteps] = displacements_summary(puck_displacements(model.replay_buffer, since))
        print(model.num_timesteps, blocks[model.num_timesteps], flush=True)
    random = displacements_summary(random_policy_displacements())
    lines = [
        "# Does GCSL-NF touch the puck? (pusher_contacts.py)",
        "",
        f"`python reproduction/benchmarks/probes/pusher_contacts.py --steps {args.steps} "
        f"--every {args.every} --seed {args.seed}`; "
        f"{versions_line()}.",
        "",
        "| policy, episodes collected | episodes | puck moved > 0.01 | puck moved > 0.1 | mean displacement |",
        "|---|---|---|---|---|",
        *(table_row(f"GCSL-NF, steps {step - args.every}-{step}", block) for step, block in blocks.items()),
        table_row("random policy", random),
    ]
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.with_suffix(".md").write_text("\n".join(lines) + "\n")
    RESULTS.with_suffix(".json").write_text(json.dumps({"args": vars(args), "gcslnf": blocks, "random": random}, indent=2))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
