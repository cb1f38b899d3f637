"""Does HER DDPG's actor saturate on Fetch Reach? Mean |action| on replay states over the first updates.

Trains HER DDPG on Fetch Reach with its settings before 57e2c47 (GCSL-NF's [400, 300] SiLU network, updates
from the third episode) and with today's defaults (the original HER's 3 x 256 ReLU network, 20 random episodes),
and every ``--every`` env steps reports the actor's mean |action| per axis on 256 replay-buffer states.

    python reproduction/benchmarks/probes/ddpg_saturation.py [--steps 2000] [--every 250] [--seed 0]

Writes reproduction/benchmarks/results/ddpg_saturation.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from gcslnf_reproduction.instruments.versions import versions_line
from sb3_gcslnf import ALGORITHMS, configure_torch_for_small_networks

ENV_ID = "sb3_gcslnf/FetchReach-v0"
RESULTS = Path(__file__).parents[1] / "results" / "ddpg_saturation.md"
SETTINGS = {
    "before 57e2c47": {"learning_starts": 100, "policy_kwargs": {"net_arch": [400, 300], "activation_fn": th.nn.SiLU}},
    "defaults": {},
}


class ActionMagnitude(BaseCallback):
    """Every ``every`` env steps once updates have begun: mean |actor(s, g)| per axis on 256 replay states."""

    def __init__(self, every: int):
        super().__init__()
        self.every, self.points = every, []

    def _on_step(self) -> bool:
        if self.num_timesteps % self.every == 0 and self.num_timesteps > self.model.learning_starts:
            states = self.model.replay_buffer.sample(256).observations
            with th.no_grad():
                self.points.append((self.num_timesteps, self.model.actor(states).abs().mean(0).numpy()))
        return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2_000)
    parser.add_argument("--every", type=int, default=250)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    entry = ALGORITHMS["her_ddpg"]
    lines = [
        "# HER DDPG on Fetch Reach: mean |action| of the actor on replay states",
        "",
        f"`python reproduction/benchmarks/probes/ddpg_saturation.py --steps {args.steps} "
        f"--every {args.every} --seed {args.seed}` "
        f"({versions_line()}). 1.00 on an axis: the tanh output is at its bound.",
        "",
        "| settings | env steps | updates | mean abs(action) x, y, z, gripper |",
        "|---|---|---|---|",
    ]
    for name, overrides in SETTINGS.items():
        model = entry.make(gym.make(ENV_ID, **entry.env_kwargs), seed=args.seed, **overrides)
        callback = ActionMagnitude(args.every)
        model.learn(args.steps, callback=callback)
        for steps, magnitude in callback.points:
            updates = steps - model.learning_starts
            lines.append(f"| {name} | {steps} | {updates} | {', '.join(f'{m:.2f}' for m in magnitude)} |")
        if not callback.points:
            lines.append(f"| {name} | - | 0 | updates begin after {model.learning_starts} steps |")
    RESULTS.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
