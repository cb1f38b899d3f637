"""HER A2C's policy entropy and final distance on point mass during training (why it lags the paper).

Every ``--every`` env steps: the mean entropy of pi(. | s, g) on 512 replayed (s, g) rows
(80% relabelled goals, as in training) and the final distance over 50 greedy episodes.
``--entropy-coef`` adds an entropy bonus to eq. 15 (0: the paper's loss), to test whether
one prevents the collapse.

    python benchmarks/her_a2c_entropy.py [--steps 10000] [--every 2500] [--seed 0] [--entropy-coef 0.0]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import torch as th

from sb3_gcslnf import HerA2C, evaluate_final_distance
from sb3_gcslnf.her_a2c.losses import a2c_actor_loss

RESULTS = Path(__file__).parent / "results"
ENV_ID = "sb3_gcslnf/PointMass-v0"


def policy_entropy(model: HerA2C, rows: int = 512) -> float:
    batch = model.replay_buffer.sample_goal_transitions(rows, model.relabel_fraction)
    with th.no_grad():
        logits = model.policy.action_logits(model._as_tensor(batch.observations), model._as_tensor(batch.goals))
        return th.distributions.Categorical(logits=logits).entropy().mean().item()


class HerA2CWithEntropyBonus(HerA2C):
    entropy_coef = 0.0

    def _actor_loss(self, log_probs, advantages, batch):
        logits = self.policy.action_logits(batch["observations"], batch["goals"])
        entropy = th.distributions.Categorical(logits=logits).entropy().mean()
        return a2c_actor_loss(log_probs, advantages) - self.entropy_coef * entropy, {}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--every", type=int, default=2_500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--entropy-coef", type=float, default=0.0)
    args = parser.parse_args()

    HerA2CWithEntropyBonus.entropy_coef = args.entropy_coef
    model = HerA2CWithEntropyBonus("MultiInputPolicy", ENV_ID, seed=args.seed)
    rows = []
    while model.num_timesteps < args.steps:
        model.learn(args.every, reset_num_timesteps=False)
        distance = evaluate_final_distance(model, gym.make(ENV_ID), n_episodes=50)["distance"].mean()
        rows.append({"steps": model.num_timesteps, "entropy": policy_entropy(model), "final_distance": float(distance)})
        print(f"{rows[-1]['steps']:>6} steps: policy entropy {rows[-1]['entropy']:.3f} "
              f"(uniform: {th.log(th.tensor(5.0)).item():.3f}), final distance {distance:.3f}", flush=True)
    output = RESULTS / f"her_a2c_entropy_coef{args.entropy_coef:g}_seed{args.seed}.json"
    output.write_text(json.dumps({"args": vars(args), "rows": rows}, indent=2))


if __name__ == "__main__":
    main()
