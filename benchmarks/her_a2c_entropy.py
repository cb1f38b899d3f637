"""HER A2C's policy entropy and final distance on point mass during training (why it lags the paper).

Every ``--every`` env steps: the mean entropy of pi(. | s, g) on 512 replayed (s, g) rows
(80% relabelled goals, as in training) and the final distance over 50 greedy episodes.
``--entropy-coef`` is ``HerA2C(ent_coef=...)``, an entropy bonus on eq. 15 (0: the paper's loss), to
test whether one prevents the collapse.

    python benchmarks/her_a2c_entropy.py [--steps 10000] [--every 2500] [--seed 0] [--entropy-coef 0.0]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import torch as th

from sb3_gcslnf import HerA2C, configure_torch_for_small_networks, evaluate_final_distance
from sb3_gcslnf.her_a2c.losses import policy_entropy

RESULTS = Path(__file__).parent / "results"
ENV_ID = "sb3_gcslnf/PointMass-v0"


def replayed_entropy(model: HerA2C, rows: int = 512) -> float:
    """Mean entropy of pi(. | s, g) on replayed rows with training's relabelling."""
    batch = model.replay_buffer.sample_goal_transitions(rows, model.relabel_fraction, model._rewards)
    with th.no_grad():
        return policy_entropy(model.policy.log_policy(batch.observations, batch.goals)).item()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--every", type=int, default=2_500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--entropy-coef", type=float, default=0.0)
    args = parser.parse_args()

    configure_torch_for_small_networks(1)
    model = HerA2C("MultiInputPolicy", ENV_ID, seed=args.seed, ent_coef=args.entropy_coef)
    rows = []
    while model.num_timesteps < args.steps:
        model.learn(args.every, reset_num_timesteps=False)
        distance = evaluate_final_distance(model, gym.make(ENV_ID), n_episodes=50)["distance"].mean()
        rows.append({"steps": model.num_timesteps, "entropy": replayed_entropy(model), "final_distance": float(distance)})
        print(
            f"{rows[-1]['steps']:>6} steps: policy entropy {rows[-1]['entropy']:.3f} "
            f"(uniform: {th.log(th.tensor(5.0)).item():.3f}), final distance {distance:.3f}",
            flush=True,
        )
    output = RESULTS / f"her_a2c_entropy_coef{args.entropy_coef:g}_seed{args.seed}.json"
    output.write_text(json.dumps({"args": vars(args), "rows": rows}, indent=2))


if __name__ == "__main__":
    main()
