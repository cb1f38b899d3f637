"""What do the algorithms collect on Fetch Push? Actions at their bounds, and episodes in which the puck moved.

Trains each algorithm with its grid defaults on Fetch Push (one seed) and, over each block of ``--every`` collected
env steps, reports the share of action components (x, y, z) at the bounds (|a| > 0.99), the share of finished
episodes in which the puck moved (by more than 1 mm in a step) and the mean gripper-to-puck distance at the ends of
those episodes. A hindsight goal on Fetch Push is the puck's position, so in an episode where the puck never moves
every goal in it is the state it started from. For GCSL-NF it also reports, on 256 hindsight tuples of the buffer,
how far the taken action a_t is from eq. 10's negative pi(s_t, g') (largest axis gap) and the critic's sigma(Q) at
each: when the two coincide, eq. 10 can only teach Q(a_t) = 1 / (1 + alpha) there, and its loss is at least
ln(1 + alpha) + alpha ln((1 + alpha) / alpha) (0.541 at alpha = 0.2).

    python reproduction/benchmarks/probes/fetch_push_signal.py [--steps 10000] [--every 1000] [--seed 0] [--algos
    gcslnf gcsl her_ddpg]
        [--variant NAME]

``--variant`` trains each algorithm with that variant of ``reproduction/benchmarks/sweep.py`` instead of its defaults. Writes
reproduction/benchmarks/results/fetch_push_signal.md and .json (with a variant: fetch_push_signal_NAME.md and .json).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.variants import settings
from sb3_gcslnf import ALGORITHMS, GCSLNF, configure_torch_for_small_networks

ENV_ID = "sb3_gcslnf/FetchPush-v0"
AT_BOUND = 0.99
PUCK_MOVED = 1e-3  # metres in one step
CRITIC_KEYS = ("taken_negative_gap", "q_taken", "q_negative")
RESULTS = Path(__file__).parents[1] / "results" / "fetch_push_signal"


def taken_and_negative(model: GCSLNF, batch_size: int = 256) -> dict[str, float]:
    """On hindsight tuples: the mean largest-axis gap |a_t - pi(s_t, g')| and sigma(Q) at a_t and at pi(s_t, g')."""
    batch = model.replay_buffer.sample_hindsight(batch_size, model._vec_normalize_env, model.future_discount)
    policy = model.policy
    with th.no_grad():
        state_goal = policy.state_goal(batch.observations, batch.goals)
        negative = policy.actor_target(state_goal)
        return {
            "taken_negative_gap": (batch.actions - negative).abs().amax(dim=1).mean().item(),
            "q_taken": th.sigmoid(policy.q_logits(state_goal, batch.actions)).mean().item(),
            "q_negative": th.sigmoid(policy.q_logits(state_goal, negative)).mean().item(),
        }


class CollectionRecord(BaseCallback):
    """Per block of ``every`` steps: actions at their bounds, episodes with the puck moved, final gripper-puck gap."""

    def __init__(self, every: int):
        super().__init__()
        self.every, self.blocks = every, []
        self._bounds, self._episodes, self._gaps, self._moved_now = [], [], [], False

    def _on_step(self) -> bool:
        action, info = self.locals["actions"][0], self.locals["infos"][0]
        self._bounds.append(np.abs(action[:3]) > AT_BOUND)
        before = self.model._last_obs["achieved_goal"][0]  # SB3 stores the transition after the callback
        done = self.locals["dones"][0]
        new_goal = self.locals["new_obs"]["achieved_goal"][0]
        after = info["terminal_observation"]["achieved_goal"] if done else new_goal
        self._moved_now |= bool(np.linalg.norm(after - before) > PUCK_MOVED)
        if done:
            self._episodes.append(self._moved_now)
            self._gaps.append(info["gripper_object_distance"])
            self._moved_now = False
        if self.num_timesteps % self.every == 0:
            self.blocks.append(
                {
                    "steps": self.num_timesteps,
                    "actions_at_bound": float(np.mean(self._bounds)),
                    "episodes_puck_moved": float(np.mean(self._episodes)) if self._episodes else float("nan"),
                    "final_gripper_object_distance": float(np.mean(self._gaps)) if self._gaps else float("nan"),
                    **(taken_and_negative(self.model) if isinstance(self.model, GCSLNF) else {}),
                }
            )
            self._bounds, self._episodes, self._gaps = [], [], []
        return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--every", type=int, default=1_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--algos", nargs="+", default=["gcslnf", "gcsl", "her_ddpg"], choices=list(ALGORITHMS))
    parser.add_argument("--variant", help="a variant of reproduction/benchmarks/sweep.py for each of --algos")
    args = parser.parse_args()
    overrides = {algo: settings(algo)[args.variant] if args.variant else {} for algo in args.algos}
    results_path = RESULTS.with_name(f"{RESULTS.name}_{args.variant}") if args.variant else RESULTS
    configure_torch_for_small_networks(1)
    command = (
        f"python reproduction/benchmarks/probes/fetch_push_signal.py --steps "
        f"{args.steps} --every {args.every} --seed {args.seed}"
        f" --algos {' '.join(args.algos)}" + (f" --variant {args.variant}" if args.variant else "")
    )
    lines = [
        "# Fetch Push: what each algorithm collects",
        "",
        f"`{command}` ({versions_line()}). Per block of {args.every} collected steps: the share of action components"
        f" x, y, z with |a| > {AT_BOUND}, the share of the block's episodes in which the puck moved, and the gripper's"
        " mean distance from the puck at their ends; GCSL-NF: on 256 hindsight tuples, the mean largest-axis gap"
        " between a_t and eq. 10's negative pi(s_t, g'), and sigma(Q) at each.",
        "",
        "| algorithm | env steps | actions at bound | episodes puck moved | final gripper-puck distance"
        " | gap a_t to pi(s_t, g') | sigma Q(a_t) | sigma Q(pi) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    results = {}
    for algo in args.algos:
        entry = ALGORITHMS[algo]
        model = entry.make(gym.make(ENV_ID, **entry.env_kwargs), seed=args.seed, **overrides[algo])
        callback = CollectionRecord(args.every)
        model.learn(args.steps, callback=callback)
        results[algo] = callback.blocks
        for block in callback.blocks:
            lines.append(
                f"| {algo} | {block['steps']} | {block['actions_at_bound']:.2f} | {block['episodes_puck_moved']:.2f}"
                f" | {block['final_gripper_object_distance']:.3f} | "
                + " | ".join(f"{block[key]:.3f}" if key in block else "—" for key in CRITIC_KEYS)
                + " |"
            )
    results_path.with_suffix(".md").write_text("\n".join(lines) + "\n")
    record = {"command": command, "versions": versions_line(), "blocks": results}
    results_path.with_suffix(".json").write_text(json.dumps(record, indent=1))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
