"""Why continuous GCSL-NF falls behind SAC + HER on gymnasium-robotics' point mazes: instruments on a run.

A run of GCSL-NF, GCSL or SAC + HER (their defaults, or ``--kwargs``) on a maze; every ``--every`` env steps, on 30 greedy
episodes from the reset seeds 10,000 onwards (T = 300; the maze keeps an episode going after the goal is reached):

- ``final``: the final ||achieved_goal - desired_goal||; ``closest``: the episode's least distance; ``reached``: the
  share of episodes that came within the env's success radius (0.45) at some step, ``kept``: that ended within it
  (reached and left: ``reached - kept``); ``speed``: ||velocity|| at the end; ``saturation``: the share of action
  components at the bounds (|a| > 0.99) over the episodes;
- the training means of the last update (``last_train_means``: L+, L_o, eq. 9's loss against 2 ln 2 = 1.386, which
  means p_phi tells no pair apart; the actor's saturation), and for GCSL-NF:
- the critic's landscape over actions at the episodes' first (s, g): Q on a 21 x 21 grid of actions; ``q_edge``: the
  share of states whose best grid action lies on the grid's edge, ``q_range``: the mean max - min of Q,
  ``q_toward``: the mean correlation over states of Q with the action's component along the goal's direction
  (1: Q prefers pushing straight at the goal, ignoring the walls), ``actor_toward``: the mean cosine of the actor's
  action with the goal's direction;
- p_phi on replayed episodes: ``p_rank``: Spearman's correlation of 1 - p(s_T, g) with ||s_T - g||, ``p_near`` /
  ``p_far``: the mean p(s_T, g) of episodes that ended within 0.45 of their goal and of the others;
- the hindsight goals of eq. 1 (uniform offsets i - t over {1..T-t}): ``hindsight_offset`` the mean i - t,
  ``hindsight_gap`` the mean ||ag_i - ag_t||.

    python reproduction/benchmarks/probes/maze_diagnosis.py --algo gcslnf --steps 20000 [--kwargs '{"tau": 0.05}']

    python reproduction/benchmarks/probes/maze_diagnosis.py --summary   # the table of the runs, beside stay and random

Writes reproduction/benchmarks/results/maze_diagnosis/<env>__<algo>[__<name>]__seed<seed>.json and prints each record;
``--summary`` writes reproduction/benchmarks/results/maze_diagnosis/<env>.md.
"""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from scipy.stats import spearmanr
from stable_baselines3 import SAC, HerReplayBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import NormalActionNoise

from gcslnf_reproduction.instruments.versions import versions
from sb3_gcslnf import GCSL, GCSLNF
from sb3_gcslnf.common.episode_buffer import future_states

OUT = Path(__file__).parents[1] / "results" / "maze_diagnosis"
# SAC + HER as the comparison measured it: SB3's defaults, but two episodes' worth of steps before learning
ALGORITHMS = {"gcslnf": GCSLNF, "gcsl": GCSL,
              "her_sac": functools.partial(SAC, replay_buffer_class=HerReplayBuffer, learning_starts=1000)}  # fmt: skip
RADIUS = 0.45  # the mazes' success radius (their compute_reward)
EPISODES, SEED = 30, 10_000


def rollouts(model: Any, env_id: str) -> tuple[dict[str, float], list[dict[str, np.ndarray]]]:
    """The greedy episodes' statistics, and each episode's first observation."""
    env = gym.make(env_id)
    finals, closest, kept, speeds, saturated, starts = [], [], [], [], [], []
    for episode in range(EPISODES):
        observation, _ = env.reset(seed=SEED + episode)
        starts.append(observation)
        distances, done = [], False
        while not done:
            action, _ = model.predict(observation, deterministic=True)
            saturated.append(np.abs(action) > 0.99)
            observation, _, terminated, truncated, _ = env.step(action)
            distances.append(np.linalg.norm(observation["achieved_goal"] - observation["desired_goal"]))
            done = terminated or truncated
        finals.append(distances[-1])
        closest.append(min(distances))
        kept.append(distances[-1] <= RADIUS)
        speeds.append(np.linalg.norm(observation["observation"][2:4]))
    record = {"final": np.mean(finals), "closest": np.mean(closest), "reached": np.mean(np.array(closest) <= RADIUS),
              "kept": np.mean(kept), "speed": np.mean(speeds), "saturation": np.mean(saturated)}  # fmt: skip
    return {key: float(value) for key, value in record.items()}, starts


def critic_landscape(model: GCSLNF, starts: list[dict[str, np.ndarray]]) -> dict[str, float]:
    """Q over a 21 x 21 grid of actions at each start (s, g), against the goal's direction."""
    grid = np.stack(np.meshgrid(np.linspace(-1, 1, 21), np.linspace(-1, 1, 21)), axis=-1).reshape(-1, 2)
    edge = np.any(np.abs(grid) == 1.0, axis=1)
    policy, actions = model.policy, th.as_tensor(grid, dtype=th.float32)
    on_edge, ranges, toward, actor_toward = [], [], [], []
    for start in starts:
        direction = start["desired_goal"] - start["achieved_goal"]
        direction = direction / max(np.linalg.norm(direction), 1e-9)
        observation, _ = policy.obs_to_tensor(start)
        with th.no_grad():
            state_goal = policy.state_goal(observation["observation"], observation["desired_goal"])
            q = th.sigmoid(policy.q_logits(state_goal.repeat(len(grid), 1), actions)).numpy()
            actor = policy.actor(state_goal).numpy()[0]
        on_edge.append(edge[np.argmax(q)])
        ranges.append(q.max() - q.min())
        toward.append(np.corrcoef(q, grid @ direction)[0, 1] if q.std() > 0 else 0.0)
        actor_toward.append(actor @ direction / max(np.linalg.norm(actor), 1e-9))
    record = {"q_edge": np.mean(on_edge), "q_range": np.mean(ranges), "q_toward": np.mean(toward),
              "actor_toward": np.mean(actor_toward)}  # fmt: skip
    return {key: float(value) for key, value in record.items()}


def distance_and_hindsight(model: GCSLNF | GCSL) -> dict[str, float]:
    """p_phi on replayed episodes (GCSL-NF) and the hindsight goals' offsets and gaps (GCSL-NF, GCSL)."""
    buffer, record = model.replay_buffer, {}
    if not hasattr(buffer, "sample_transitions"):  # SB3's HerReplayBuffer
        return record
    index = buffer.sample_transitions(2048)
    future = future_states(index, getattr(model, "future_discount", None))
    gaps = np.linalg.norm(buffer.achieved_goals(index, future) - buffer.achieved_goals(index, index.step), axis=-1)
    record["hindsight_offset"], record["hindsight_gap"] = float(np.mean(future - index.step)), float(gaps.mean())
    if isinstance(model, GCSLNF):
        rows = buffer.sample_original(2048)
        with th.no_grad():
            p = model.distance.proximity(rows.final_achieved_goals, rows.desired_goals).numpy()
        ended = (rows.final_achieved_goals - rows.desired_goals).norm(dim=1).numpy()
        record["p_rank"] = float(spearmanr(1 - p, ended).statistic)
        near = ended <= RADIUS
        record["p_near"] = float(p[near].mean()) if near.any() else float("nan")
        record["p_far"] = float(p[~near].mean())
    return record


class Instruments(BaseCallback):
    def __init__(self, env_id: str, every: int):
        super().__init__()
        self.env_id, self.every, self.history = env_id, every, []

    def _on_step(self) -> bool:
        if self.num_timesteps % self.every:
            return True
        model = self.model
        record: dict[str, Any] = {"steps": self.num_timesteps}
        episodes, starts = rollouts(model, self.env_id)
        record.update(episodes)
        record.update(getattr(model, "last_train_means", {}))
        if isinstance(model, GCSLNF):
            record.update(critic_landscape(model, starts))
        record.update(distance_and_hindsight(model))
        self.history.append(record)
        print(json.dumps({key: round(value, 3) for key, value in record.items()}), flush=True)
        return True


class StillOrRandom:
    """The no-learning levels' policies for ``rollouts``: zero force (stay), or uniform random actions."""

    def __init__(self, space: gym.spaces.Box, random: bool):
        self.space, self.random = space, random
        space.seed(SEED)

    def predict(self, observation: Any, deterministic: bool = True) -> tuple[np.ndarray, None]:
        return (self.space.sample() if self.random else np.zeros(self.space.shape, self.space.dtype)), None


SUMMARY_KEYS = ("final", "closest", "reached", "kept", "speed", "saturation", "loss_distance", "q_edge", "actor_toward",
                "p_rank", "p_near", "p_far", "original_fraction", "hindsight_offset", "hindsight_gap")  # fmt: skip


def summary(env_id: str) -> None:
    """The last record of every run of ``env_id``, beside the stay and random levels: OUT/<env>.md."""
    space = gym.make(env_id).action_space
    assert isinstance(space, gym.spaces.Box)
    levels = {kind: rollouts(StillOrRandom(space, kind == "random"), env_id)[0] for kind in ("stay", "random")}
    lines = [f"The last record of each run ({Path(__file__).name}), and the mean over its seeds where it has several; "
             f"30 greedy episodes from the reset seeds {SEED} onwards; "
             f"{', '.join(f'{name} {version}' for name, version in versions().items())}.", "",
             "| run | env steps | " + " | ".join(SUMMARY_KEYS) + " |", "|---|---|" + "---|" * len(SUMMARY_KEYS)]  # fmt: skip
    for kind, record in levels.items():
        lines.append(f"| {kind} | — | " + " | ".join(f"{record[key]:.3f}" if key in record else "" for key in SUMMARY_KEYS)
                     + " |")  # fmt: skip
    runs: dict[tuple[str, int], dict[int, dict[str, Any]]] = {}  # (label, env steps) -> seed -> last record
    for path in sorted(OUT.glob(f"{env_id}__*.json")):
        run = json.loads(path.read_text())
        label = " ".join(filter(None, [run["command"]["algo"], run["command"]["name"]]))
        runs.setdefault((label, run["history"][-1]["steps"]), {})[run["command"]["seed"]] = run["history"][-1]
    for (label, steps), by_seed in runs.items():
        rows = {f"{label}, seed {seed}": [last] for seed, last in sorted(by_seed.items())}
        if len(by_seed) > 1:
            rows = {f"{label}, seed 0": [by_seed[0]], f"{label}, mean of {len(by_seed)}": list(by_seed.values())}
        for name, lasts in rows.items():
            cells = [f"{np.mean([last[key] for last in lasts]):.3f}" if key in lasts[0] else "" for key in SUMMARY_KEYS]
            lines.append(f"| {name} | {steps // 1000}k | " + " | ".join(cells) + " |")
    (OUT / f"{env_id}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="PointMaze_UMaze-v3")
    parser.add_argument("--algo", choices=ALGORITHMS, default="gcslnf")
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--every", type=int, default=5_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--kwargs", type=json.loads, default={}, help="constructor arguments, as JSON")
    parser.add_argument("--noise", type=float, default=0.0, help="std of Gaussian action noise when collecting")
    parser.add_argument("--name", default="", help="names the kwargs in the result file's name")
    parser.add_argument("--summary", action="store_true", help="only write the table of the runs made")
    args = parser.parse_args()
    import gymnasium_robotics

    gym.register_envs(gymnasium_robotics)
    if args.summary:
        summary(args.env)
        return
    th.set_num_threads(1)
    env = gym.make(args.env)
    if args.noise:
        args.kwargs["action_noise"] = NormalActionNoise(np.zeros(2), np.full(2, args.noise))
    model = ALGORITHMS[args.algo]("MultiInputPolicy", env, seed=args.seed, **args.kwargs)
    instruments = Instruments(args.env, args.every)
    model.learn(args.steps, callback=instruments)
    name = "__".join(filter(None, [args.env, args.algo, args.name, f"seed{args.seed}"]))
    OUT.mkdir(parents=True, exist_ok=True)
    args.kwargs.pop("action_noise", None)
    record = {"command": vars(args), "history": instruments.history, "versions": versions()}
    (OUT / f"{name}.json").write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()
