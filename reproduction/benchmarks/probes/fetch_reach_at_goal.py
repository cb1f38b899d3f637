"""Why GCSL-NF's Fetch Reach arm ends far from a goal it has passed: does its critic tell staying from drifting?

Trains GCSL-NF and GCSL with their defaults on Fetch Reach (same seed and steps), then over greedy episodes (fixed
seeds) reports the final distance, the least distance of each episode and the mean |action| (x, y, z) at the
states within Fetch's 0.05 success radius. At those states it compares GCSL-NF's critic sigma(Q(a | s, g)) at the
actor's action, at the same action with x, y, z set to 0 (stay), and at uniform random actions.

    python reproduction/benchmarks/probes/fetch_reach_at_goal.py [--steps 20000] [--seed 0] [--episodes 20]

Writes reproduction/benchmarks/results/fetch_reach_at_goal.md and .json.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from gcslnf_reproduction.instruments.rollout import greedy, play_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.spec import CURVE_SEED
from sb3_gcslnf import ALGORITHMS, configure_torch_for_small_networks

ENV_ID = "sb3_gcslnf/FetchReach-v0"
SUCCESS_RADIUS = 0.05  # Fetch's distance_threshold
RESULTS = Path(__file__).parents[1] / "results" / "fetch_reach_at_goal"


def critic_at(model, obs: dict[str, np.ndarray], action: np.ndarray, n_random: int = 256) -> dict[str, float]:
    """GCSL-NF's sigma(Q) at the actor's action, at it with the arm's motion set to 0, and at random actions."""
    policy = model.policy
    observation, goal = (th.as_tensor(obs[key][None], dtype=th.float32) for key in ("observation", "desired_goal"))
    state_goal = policy.state_goal(observation, goal)
    actor = th.as_tensor(action[None], dtype=th.float32)
    stay = actor.clone()
    stay[:, :3] = 0.0  # the gripper's own dimension (4th) kept
    random = th.rand(n_random, actor.shape[1], generator=th.Generator().manual_seed(0)) * 2 - 1
    with th.no_grad():
        return {
            "actor": th.sigmoid(policy.q_logits(state_goal, actor)).item(),
            "stay": th.sigmoid(policy.q_logits(state_goal, stay)).item(),
            "random": th.sigmoid(policy.q_logits(state_goal.repeat(n_random, 1), random)).mean().item(),
        }


def measure(model, episodes: int, with_critic: bool) -> dict[str, float]:
    """Final and least distance per episode, |a| and (GCSL-NF) the critic at the states within the radius."""
    finals, least, motion, critic = [], [], [], []
    for steps in play_episodes(ENV_ID, greedy(model), episodes, CURVE_SEED):
        for step in steps:
            obs, action = step.observation, step.action
            if np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]) < SUCCESS_RADIUS:
                motion.append(float(np.abs(action[:3]).mean()))
                if with_critic:
                    critic.append(critic_at(model, obs, action))
        distances = [step.info["distance"] for step in steps]
        finals.append(distances[-1])
        least.append(min(distances))
    result = {"final": float(np.mean(finals)), "least": float(np.mean(least)), "states_in_radius": len(motion),
              "motion_in_radius": float(np.mean(motion)) if motion else float("nan")}  # fmt: skip
    if critic:
        result.update({f"critic_{key}": float(np.mean([c[key] for c in critic])) for key in critic[0]})
        result["share_stay_above_actor"] = float(np.mean([c["stay"] > c["actor"] for c in critic]))
    return result


def row(name: str, result: dict[str, float]) -> str:
    """One line of the table: final and least distance, states within the radius, the motion there."""
    return (f"| {name} | {result['final']:.3f} | {result['least']:.3f} | {result['states_in_radius']} | "
            f"{result['motion_in_radius']:.3f} |")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--episodes", type=int, default=20)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    found = {}
    for algo in ("gcslnf", "gcsl"):
        entry = ALGORITHMS[algo]
        model = entry.make(gym.make(ENV_ID, **entry.env_kwargs), seed=args.seed).learn(args.steps)
        found[algo] = measure(model, args.episodes, with_critic=algo == "gcslnf")
        print(algo, found[algo], flush=True)
    lines = [
        "# Fetch Reach: does GCSL-NF's arm stop at the goal?",
        "",
        f"`python reproduction/benchmarks/probes/fetch_reach_at_goal.py --steps {args.steps} "
        f"--seed {args.seed} --episodes {args.episodes}`"
        f" (each algorithm's defaults, {args.episodes} greedy episodes from reset seed {CURVE_SEED}; {versions_line()}).",
        "",
        "| | final distance | least distance in the episode | states within 0.05 | mean abs(action) x, y, z there |",
        "|---|---|---|---|---|",
        *[row(ALGORITHMS[algo].paper_name, result) for algo, result in found.items()],
        "",
    ]
    nf = found["gcslnf"]
    if "critic_actor" in nf:
        lines += [
            "GCSL-NF's critic sigma(Q(a | s, g)) at the states within 0.05 of the goal:",
            "",
            "| actor's action | the same, arm motion 0 (stay) | uniform random actions | share of states where stay > actor |",
            "|---|---|---|---|",
            f"| {nf['critic_actor']:.3f} | {nf['critic_stay']:.3f} | {nf['critic_random']:.3f} | "
            f"{nf['share_stay_above_actor']:.2f} |",
        ]
    RESULTS.with_suffix(".md").write_text("\n".join(lines) + "\n")
    RESULTS.with_suffix(".json").write_text(json.dumps({"arguments": vars(args), "results": found}, indent=1))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
