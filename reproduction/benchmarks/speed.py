"""How fast GCSL-NF reaches a working agent, and where its time goes, beside SB3's DQN + HER on the same machine.

One run prints and writes:
- time-to-target: env steps and training wall time until the greedy final distance (50 episodes, fixed
  seeds, every ``--eval-every`` steps) is <= 0.10 on point mass and <= 0.60 on four-room (capped at 60k steps),
  for GCSL-NF with its defaults and DQN + HER with the paper's settings, on each of ``--seeds``; the ratio is
  of the medians over seeds, a seed that never reaches the target counting with its time at the cap;
- env steps/s of both at one gradient step per env step (otherwise their defaults), timed in turns;
- GCSL-NF's gradient step against a pure-torch loop doing the same network work on preallocated tensors;
- the cost of GCSL-NF's sampler calls with 1e4 and 1e6 transitions stored, beside the floor of their memory
  reads (as many random row gathers from the same arrays, with no other work) and SB3's own
  ``DictReplayBuffer.sample(256)`` on the same buffers, and the bytes per stored transition.

    python reproduction/benchmarks/speed.py [--seed 0] [--seeds 0 1 2] [--skip-time-to-target]
    python reproduction/benchmarks/speed.py --from-json   # the report of the committed figures, with each target's
    pass or fail

Each part runs alone on one torch thread (``configure_torch_for_small_networks``); run it on an idle machine.
Per-step figures that are compared (sampler sizes, gradient step and its floor, env steps/s) are timed in turns,
the median of 7 rounds, so that the drift of a shared machine hits both sides alike.
Writes reproduction/benchmarks/results/speed.{md,json}.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.env_util import make_vec_env

from gcslnf_reproduction.instruments.buffer_timing import (
    bytes_per_transition,
    filled_buffer,
    gather_floor,
    interleaved_milliseconds,
    sampler_calls,
    sb3_sampler_call,
)
from gcslnf_reproduction.instruments.versions import versions, versions_line
from gcslnf_reproduction.spec import CURVE_SEED
from gcslnf_reproduction.tables import TIME_TO_TARGET
from sb3_gcslnf import ALGORITHMS, GCSLNF, configure_torch_for_small_networks, evaluate_final_distance
from sb3_gcslnf.common.torch_layers import default_optimizer_kwargs, mlp

RESULTS = Path(__file__).parent / "results" / "speed"
CONTENDERS = ("gcslnf", "her_dqn")


EQUAL_UPDATES = {"train_freq": 1, "gradient_steps": 1}  # one gradient step per env step, whatever the defaults


def build(algo: str, env_id: str, seed: int, **overrides):
    entry = ALGORITHMS[algo]
    return entry.make(gym.make(env_id, **entry.env_kwargs), seed=seed, **overrides)


def time_to_target(algo: str, env_id: str, seed: int, every: int, cap: int = 60_000) -> dict:
    """Env steps and training seconds until the greedy final distance reaches the env's target (or the cap)."""
    model, seconds, distance = build(algo, env_id, seed), 0.0, float("inf")
    while model.num_timesteps < cap and distance > TIME_TO_TARGET[env_id]:
        started = time.perf_counter()
        model.learn(every, reset_num_timesteps=False)
        seconds += time.perf_counter() - started
        distance = float(
            evaluate_final_distance(model, make_vec_env(env_id, n_envs=1, seed=CURVE_SEED), 50)["distance"].mean()
        )
    reached = distance <= TIME_TO_TARGET[env_id]
    return {"algo": algo, "env_id": env_id, "seed": seed, "reached": reached, "steps": model.num_timesteps,
            "seconds": seconds, "final_distance": distance}  # fmt: skip


def steps_per_second(seed: int, chunk: int = 500, warmup: int = 1_000) -> dict[str, float]:
    """Env steps/s of each contender on point mass at one gradient step per env step (the rest of each
    algorithm's defaults), timed in turns of ``chunk`` env steps after ``warmup``."""
    models = {algo: build(algo, "sb3_gcslnf/PointMass-v0", seed, **EQUAL_UPDATES).learn(warmup) for algo in CONTENDERS}
    learn = {algo: partial(model.learn, chunk, reset_num_timesteps=False) for algo, model in models.items()}
    return {algo: 1000 * chunk / milliseconds for algo, milliseconds in interleaved_milliseconds(learn, 1).items()}


STEPS_PER_CALL = 10


def gradient_steps(model: GCSLNF) -> Callable[[], None]:
    """``STEPS_PER_CALL`` GCSL-NF gradient steps (sampling, losses, both updates, logging)."""
    return lambda: model.train(gradient_steps=STEPS_PER_CALL, batch_size=model.batch_size)


def torch_floor(model: GCSLNF) -> Callable[[], None]:
    """The same network work as ``STEPS_PER_CALL`` GCSL-NF (Discrete) gradient steps on preallocated tensors: Q
    forward/backward on batch rows, p_phi forward on the L_o targets and forward/backward on its pairs, one Adam
    step each."""
    batch, pairs = model.batch_size, 3 * max(model.batch_size // 3, 1)
    observation_dim, goal_dim = model.policy.observation_dim, model.policy.goal_dim
    q_net = mlp(observation_dim + goal_dim, int(model.action_space.n), model.policy.net_arch)
    p_net = mlp(2 * goal_dim, 1, model.policy.net_arch)
    optimizers = [
        th.optim.Adam(net.parameters(), lr=1e-3, **default_optimizer_kwargs(th.optim.Adam, None)) for net in (q_net, p_net)
    ]
    q_inputs, p_inputs = th.randn(batch, observation_dim + goal_dim), th.randn(pairs, 2 * goal_dim)
    target_inputs, actions = th.randn(batch // 2, 2 * goal_dim), th.randint(0, int(model.action_space.n), (batch,))

    def step() -> None:
        with th.no_grad():
            targets = th.sigmoid(p_net(target_inputs)).squeeze(1)
        logits = q_net(q_inputs)
        taken = logits.gather(1, actions[:, None]).squeeze(1)
        loss = F.softplus(-taken).mean() + F.softplus(logits).sum(1).mean()
        loss = loss + F.binary_cross_entropy_with_logits(taken[: len(targets)], targets) + F.softplus(p_net(p_inputs)).mean()
        for optimizer in optimizers:
            optimizer.zero_grad(set_to_none=True)
        loss.backward()
        for optimizer in optimizers:
            optimizer.step()

    def steps() -> None:
        for _ in range(STEPS_PER_CALL):
            step()

    return steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the per-step figures")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="seeds of the time-to-target runs")
    parser.add_argument("--eval-every", type=int, default=2_500)
    parser.add_argument("--skip-time-to-target", action="store_true")
    parser.add_argument("--from-json", action="store_true", help="rewrite the report of the committed figures, timing nothing")
    args = parser.parse_args()
    if args.from_json:
        text = report(json.loads(RESULTS.with_suffix(".json").read_text()))
        print(text)
        RESULTS.with_suffix(".md").write_text(text)
        return
    configure_torch_for_small_networks(1)
    figures: dict = {"versions": versions(), "seed": args.seed}

    small, large = filled_buffer(10_000), filled_buffer(1_000_000)
    calls = {"sampler_ms": sampler_calls, "gather_floor_ms": gather_floor, "sb3_sampler_ms": sb3_sampler_call}
    buffers = {"1e4": small, "1e6": large}
    timed = {(name, size): make(buffer) for name, make in calls.items() for size, buffer in buffers.items()}
    times = interleaved_milliseconds(timed, 500)
    for name in calls:
        figures[name] = {size: times[name, size] for size in buffers}
    figures["bytes_per_transition"] = bytes_per_transition(small)
    print(f"sampler: {figures['sampler_ms']} ms, {figures['bytes_per_transition']:.0f} bytes/transition", flush=True)

    model = build("gcslnf", "sb3_gcslnf/PointMass-v0", args.seed).learn(2_000)
    times = interleaved_milliseconds({"step": gradient_steps(model), "floor": torch_floor(model)}, 5)
    step, floor = times["step"] / STEPS_PER_CALL, times["floor"] / STEPS_PER_CALL
    figures["gradient_step_ms"], figures["torch_floor_ms"] = step, floor
    print(f"gradient step {step:.2f} ms, pure-torch floor {floor:.2f} ms, ratio {step / floor:.2f}", flush=True)

    figures["steps_per_second"] = steps_per_second(args.seed)
    print(f"env steps/s: {figures['steps_per_second']}", flush=True)

    if not args.skip_time_to_target:
        figures["time_to_target"] = []
        for env_id in TIME_TO_TARGET:
            for algo in CONTENDERS:
                for seed in args.seeds:
                    figures["time_to_target"].append(time_to_target(algo, env_id, seed, args.eval_every))
                    print(figures["time_to_target"][-1], flush=True)
    text = report(figures)
    print(text)
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.with_suffix(".md").write_text(text)
    RESULTS.with_suffix(".json").write_text(json.dumps(figures, indent=2))


def report(figures: dict) -> str:
    sampler, floor, sb3_sampler = figures["sampler_ms"], figures["gather_floor_ms"], figures["sb3_sampler_ms"]
    speed = figures["steps_per_second"]
    lines = [
        f"# Speed of GCSL-NF beside DQN + HER ({Path(__file__).name})",
        "",
        f"Per-step figures on seed {figures['seed']}; one torch thread, one part at a time; {versions_line()}.",
        "",
        "| figure | value |",
        "|---|---|",
        f"| sampler calls of one step, 1e4 stored | {sampler['1e4']:.3f} ms |",
        f"| sampler calls of one step, 1e6 stored | {sampler['1e6']:.3f} ms ({sampler['1e6'] / sampler['1e4']:.2f}x) |",
        f"| their row reads alone (gather floor), 1e4 / 1e6 stored | {floor['1e4']:.3f} / {floor['1e6']:.3f} ms "
        f"({floor['1e6'] / floor['1e4']:.2f}x) |",
        f"| growth from 1e4 to 1e6, sampler / gather floor | {1000 * (sampler['1e6'] - sampler['1e4']):.0f} / "
        f"{1000 * (floor['1e6'] - floor['1e4']):.0f} µs |",
        f"| SB3 DictReplayBuffer.sample(256), 1e4 / 1e6 stored | {sb3_sampler['1e4']:.3f} / {sb3_sampler['1e6']:.3f} ms "
        f"({sb3_sampler['1e6'] / sb3_sampler['1e4']:.2f}x) |",
        f"| bytes per stored transition (point mass) | {figures['bytes_per_transition']:.0f} |",
        f"| GCSL-NF gradient step | {figures['gradient_step_ms']:.2f} ms |",
        f"| pure-torch floor of that step | {figures['torch_floor_ms']:.2f} ms "
        f"({figures['gradient_step_ms'] / figures['torch_floor_ms']:.2f}x) |",
        f"| env steps/s, GCSL-NF / DQN + HER (1 update per step) | {speed['gcslnf']:.0f} / {speed['her_dqn']:.0f} "
        f"({speed['gcslnf'] / speed['her_dqn']:.2f}x) |",
    ]
    runs = figures.get("time_to_target", [])
    if runs:
        lines += ["", "Time to target per seed (training seconds, evaluation excluded):", ""]
        lines += [
            "| env | algorithm | seed | reached | env steps | seconds | final distance |",
            "|---|---|---|---|---|---|---|",
        ]
        lines += [
            f"| {run['env_id'].split('/')[1]} | {ALGORITHMS[run['algo']].paper_name} | {run['seed']} | "
            f"{'yes' if run['reached'] else 'no'} | {run['steps']} | {run['seconds']:.0f} | {run['final_distance']:.3f} |"
            for run in runs
        ]
        lines += [
            "",
            "| env | GCSL-NF median seconds (reached) | DQN + HER median seconds (reached) | ratio |",
            "|---|---|---|---|",
        ]
        for env_id in TIME_TO_TARGET:
            medians = {algo: median_seconds(runs, env_id, algo) for algo in CONTENDERS}
            cells = [f"{seconds:.0f} ({reached})" for seconds, reached in medians.values()]
            lines.append(
                f"| {env_id.split('/')[1]} | {' | '.join(cells)} | {medians['gcslnf'][0] / medians['her_dqn'][0]:.2f} |"
            )
    lines += ["", "| target | measured | |", "|---|---|---|"]
    lines += [f"| {name} | {value} | {'pass' if passed else 'fail'} |" for name, value, passed in targets(figures)]
    return "\n".join(lines) + "\n"


SAMPLER_SLACK_US = 25.0  # the sampler may grow from 1e4 to 1e6 stored by its gather floor's growth plus this


def targets(figures: dict) -> list[tuple[str, str, bool]]:
    """Each speed target: what it asks, what this run measured, and whether it passes."""
    sampler, floor = figures["sampler_ms"], figures["gather_floor_ms"]
    growth, floor_growth = (1000 * (times["1e6"] - times["1e4"]) for times in (sampler, floor))
    step_ratio = figures["gradient_step_ms"] / figures["torch_floor_ms"]
    found = [
        (f"sampler growth 1e4 -> 1e6 <= gather floor's growth + {SAMPLER_SLACK_US:.0f} µs",
         f"{growth:.0f} µs against {floor_growth:.0f} + {SAMPLER_SLACK_US:.0f} µs", growth <= floor_growth + SAMPLER_SLACK_US),
        ("gradient step <= 1.3x its pure-torch floor", f"{step_ratio:.2f}x", step_ratio <= 1.3),
    ]  # fmt: skip
    runs = figures.get("time_to_target", [])
    for env_id in TIME_TO_TARGET if runs else ():
        ratio = median_seconds(runs, env_id, "gcslnf")[0] / median_seconds(runs, env_id, "her_dqn")[0]
        found.append((f"time to target on {env_id.split('/')[1]} <= 1.0x DQN + HER", f"{ratio:.2f}x", ratio <= 1.0))
    return found


def median_seconds(runs: list[dict], env_id: str, algo: str) -> tuple[float, str]:
    """Median training seconds to the target over seeds (an unreached seed counts with its time at the cap)
    and how many seeds reached it, as "k/n"."""
    mine = [run for run in runs if run["env_id"] == env_id and run["algo"] == algo]
    return float(np.median([run["seconds"] for run in mine])), f"{sum(run['reached'] for run in mine)}/{len(mine)}"


if __name__ == "__main__":
    main()
