"""Where GCSL-NF loses on the point mass with obstacle: episodes the disc blocks vs free ones, how they fail,
and how saturated Q's logits are.

For each variant it trains one model (``--steps``, ``--seed``), then plays 200 greedy episodes (reset seeds
20000..20199, the harness's final evaluation) and splits them by whether the straight start-goal segment
crosses the disc. Per group: the final distance, the share of episodes ending against the disc, the share
of steps that do not move while away from the goal (stuck, staying), and the closest the path came to the goal. Over 512 random
(state, goal) pairs: the median greedy logit of Q and its median gap to the runner-up (Q's sigmoids saturate
at 0 where logits fall far below it, and BCE's gradient, sigmoid(x) - y, vanishes there).

    python reproduction/benchmarks/probes/obstacle_failures.py --steps 15000 --seed 0

Blocked episodes are also split by whether a monotone path exists: with the four moves every path that never steps
away from the goal is as short as the L1 distance, and such a path misses the disc unless both axis-first
paths (x then y, y then x) cross it; only then does the shortest path need a detour (the env's ``info["route"]``).

Variants: ``straight_line`` (the env's scripted policy), ``her_dqn`` (the paper's HER DQN), ``gcsl``, ``default``
(GCSL-NF's defaults), GCSL-NF with ``threshold25`` (n = 25), ``adamw`` (AdamW, weight decay 0.01),
and two probes that are not package options, patched onto one model here: ``target_floor`` (L_o targets
max(p, 0.05)) and ``epsilon`` (5% uniform random actions while collecting). Writes
reproduction/benchmarks/results/obstacle_failures.{md,json} (variants already there are kept).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from gcslnf_reproduction.instruments.diagnostics import top_two_scores
from gcslnf_reproduction.instruments.rollout import greedy, play_episodes
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.spec import FINAL_SEED
from sb3_gcslnf import ALGORITHMS, ENVIRONMENTS, configure_torch_for_small_networks

ENV = "sb3_gcslnf/PointMassObstacle-v0"
RESULTS = Path(__file__).parents[1] / "results" / "obstacle_failures"
GCSLNF_VARIANTS = {
    "default": {},
    "threshold25": {"distance_kwargs": {"threshold": 25}},
    "adamw": {"policy_kwargs": {"optimizer_class": th.optim.AdamW, "optimizer_kwargs": {"weight_decay": 0.01}}},
    "target_floor": {},
    "epsilon": {},
}


def with_target_floor(model, floor: float = 0.05):
    """Probe: the L_o targets become max(p(s_T, g), floor) (a finite optimum for the failing actions' logits)."""
    inner = model.distance.loss_and_proximity

    def floored(*args):
        loss, proximity = inner(*args)
        return loss, proximity.clamp(min=floor)

    model.distance.loss_and_proximity = floored
    return model


def with_epsilon(model, epsilon: float = 0.05):
    """Probe: while collecting (SB3 asks for a non-deterministic action), a uniform random action with prob. epsilon."""
    greedy = model.policy._predict

    def explore(observation, deterministic: bool = True):
        actions = greedy(observation, deterministic)
        if deterministic:
            return actions
        random = th.randint(0, int(model.action_space.n), actions.shape, device=actions.device)
        return th.where(th.rand(actions.shape, device=actions.device) < epsilon, random, actions)

    model.policy._predict = explore
    return model


def train(variant: str, steps: int, seed: int):
    """The trained model of a variant, or None for the scripted straight line."""
    if variant == "straight_line":
        return None
    algo = variant if variant in ("her_dqn", "gcsl") else "gcslnf"
    entry = ALGORITHMS[algo]
    model = entry.make(gym.make(ENV, **entry.env_kwargs), seed=seed, **GCSLNF_VARIANTS.get(variant, {}))
    model = {"target_floor": with_target_floor, "epsilon": with_epsilon}.get(variant, lambda m: m)(model)
    return model.learn(steps)


def play(model, episodes: int = 200, seed: int = FINAL_SEED) -> dict[str, dict[str, float]]:
    rows = []
    for steps in play_episodes(ENV, ENVIRONMENTS[ENV].scripted_policy if model is None else greedy(model), episodes, seed):
        goal, route = steps[0].observation["desired_goal"], steps[0].info["route"]  # the env's kind of episode
        closest, still = np.inf, 0
        for step in steps:
            after = step.next_observation["achieved_goal"]
            away = float(np.linalg.norm(after - goal))
            moved = np.linalg.norm(after - step.observation["achieved_goal"])
            still += moved < 0.02 and away > 0.1  # moves are 0.05 (+ noise)
            closest = min(closest, away)
        end = steps[-1].next_observation["achieved_goal"]
        rows.append((route != "free", np.linalg.norm(end - goal), np.linalg.norm(end) < 0.43, still / len(steps), closest,
                     route == "detour"))  # fmt: skip
    table = np.array(rows, dtype=float)
    groups = {"free": table[:, 0] == 0, "blocked": table[:, 0] == 1, "axis": (table[:, 0] == 1) & (table[:, 5] == 0),
              "detour": table[:, 5] == 1}  # fmt: skip
    return {
        name: {"episodes": int(mask.sum()), "final_distance": float(table[mask, 1].mean()),
               "ends_at_disc": float(table[mask, 2].mean()), "still_steps": float(table[mask, 3].mean()),
               "closest": float(table[mask, 4].mean())}
        for name, mask in groups.items()
    }  # fmt: skip


def saturation(model, pairs: int = 512, seed: int = 30_000) -> dict[str, float]:
    if model is None or not hasattr(model.policy, "action_scores"):
        return {}
    env = gym.make(ENV)
    observations = [env.reset(seed=seed + i)[0] for i in range(pairs)]
    top = top_two_scores(model.policy, {key: np.stack([o[key] for o in observations]) for key in observations[0]})
    return {"greedy_logit": float(np.median(top[:, 0])), "margin": float(np.median(top[:, 0] - top[:, 1])),
            "saturated_share": float(np.mean(top[:, 0] < -5))}  # fmt: skip


def report(results: dict) -> str:
    groups = next(iter(results["variants"].values()))
    lines = [
        f"# Where GCSL-NF loses on the obstacle ({Path(__file__).name})",
        "",
        f"One model per variant, seed {results['seed']}, {results['steps']} env steps; 200 greedy episodes (reset seeds "
        f"20000..20199); {versions_line()}. Blocked: the straight start-goal segment crosses the disc. Still steps: "
        "steps that move less than 0.02 while more than 0.1 from the goal (pushing into the disc or a wall, staying). "
        f"Of the {groups['blocked']['episodes']} blocked episodes, {groups['axis']['episodes']} have a monotone path "
        f"around the disc and {groups['detour']['episodes']} need a detour. "
        "Logits over 512 random (state, goal) pairs (medians; saturated: greedy logit < -5).",
        "",
        "| variant | free: final | blocked: final | blocked: ends at disc | still steps free / blocked "
        "| closest free / blocked | blocked, monotone path: final | detour needed: final | greedy logit | margin to runner-up "
        "| saturated |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in results["variants"].items():
        free, blocked_ = row["free"], row["blocked"]
        logits = (f"{row['greedy_logit']:.1f} | {row['margin']:.1f} | {row['saturated_share']:.2f}"
                  if "greedy_logit" in row else "— | — | —")  # fmt: skip
        lines.append(
            f"| {name} | {free['final_distance']:.3f} | {blocked_['final_distance']:.3f} | {blocked_['ends_at_disc']:.2f} "
            f"| {free['still_steps']:.2f} / {blocked_['still_steps']:.2f} | {free['closest']:.3f} / {blocked_['closest']:.3f} "
            f"| {row['axis']['final_distance']:.3f} | {row['detour']['final_distance']:.3f} | {logits} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", nargs="+", default=["straight_line", "her_dqn", "gcsl", *GCSLNF_VARIANTS])
    parser.add_argument("--steps", type=int, default=15_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    path = RESULTS.with_suffix(".json")
    results = json.loads(path.read_text()) if path.exists() else {}
    if results.get("steps") != args.steps or results.get("seed") != args.seed:
        results = {"steps": args.steps, "seed": args.seed, "variants": {}}
    for variant in args.variants:
        model = train(variant, args.steps, args.seed)
        results["variants"][variant] = {**play(model), **saturation(model)}
        print(variant, json.dumps(results["variants"][variant]), flush=True)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(results, indent=1))
    text = report(results)
    print(text)
    RESULTS.with_suffix(".md").write_text(text)


if __name__ == "__main__":
    main()
