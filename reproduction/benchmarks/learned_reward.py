"""HER rewarded by the learned distance p_phi (``LearnedRewardHerReplayBuffer``) beside HER's L2 reward and GCSL-NF:
final distances per reward form, heatmaps of both rewards on four-room and LiDAR, how each ranks four-room's
shortest path, and how much each reward form varies over four-room's near and far pairs.

    python reproduction/benchmarks/sweep.py --algo her_dqn_learned --rows four_room obstacle --keep-models \\
        --variants default proximity_minus_one threshold --seeds 0 1 2 \\
        --results reproduction/benchmarks/results/sweeps/learned_reward
    python reproduction/benchmarks/sweep.py --algo her_dqn_learned --rows lidar pusher --keep-models --variants default \\
        --seeds 0 1 2 --results reproduction/benchmarks/results/sweeps/learned_reward
    python -m gcslnf_reproduction run --rows car_point_mass car_four_room --algos her_ddpg_learned --seeds 0 1 2
    python reproduction/benchmarks/learned_reward.py [--results reproduction/benchmarks/results/sweeps/learned_reward]

The tables come from the result files, to ``<results>/comparison.md``. The heatmaps, p_phi's ranks of the shortest
path and the reward spread come from the seed-0 models the sweep keeps (``--keep-models``; not committed) of the
default reward form, to ``docs/learned_reward_heatmaps.png``, ``<results>/figures.json`` and
``<results>/reward_spread.md``; where a model is not kept, its figures already written are left as they are.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import matplotlib
import numpy as np
import torch as th
from stable_baselines3.common.vec_env import DummyVecEnv

from gcslnf_reproduction.curves import Results
from gcslnf_reproduction.instruments.diagnostics import probe_observations
from gcslnf_reproduction.instruments.distance_ranks import rank_correlations
from gcslnf_reproduction.instruments.heatmaps import goal_map, plot_goal_map
from gcslnf_reproduction.instruments.versions import versions_line
from gcslnf_reproduction.report import finals, load_results
from gcslnf_reproduction.spec import CURVE_SEED
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf import configure_torch_for_small_networks
from sb3_gcslnf.her import LearnedRewardDQN, LearnedRewardHerReplayBuffer
from sb3_gcslnf.her.learned_reward import DEFAULT_REWARD_FORM, REWARD_FORMS

matplotlib.use("Agg")
from matplotlib import pyplot as plt

ROOT = Path(__file__).resolve().parents[2]  # the repository
RESULTS = ROOT / "reproduction/benchmarks/results/sweeps/learned_reward"
GRID, DOCS = ROOT / "reproduction/grid/results", ROOT / "docs"
FOUR_ROOM = "sb3_gcslnf/FourRoom-v0"
REFERENCES = {"four_room": (-0.6, -0.6), "lidar": (100.0, 90.0)}  # the goal marked on each heatmap
GOAL_KWARGS = {"four_room": {}, "lidar": {"heading_index": 0}}
FORM_NAMES = {"log_proximity": "log p", "proximity_minus_one": "p - 1", "threshold": "threshold"}
# the sweep's label of each form (its variant: the default form's is the algorithm's name) -> the form's name
FORMS = {"her_dqn_learned" + ("" if form == DEFAULT_REWARD_FORM else f"-{form}"): name for form, name in FORM_NAMES.items()}
LEARNED_REWARD_ROWS = ("four_room", "obstacle", "lidar", "pusher", "car_point_mass", "car_four_room")  # the grid's
SPREAD_PAIRS = 4096


class L2Proximity:
    """exp(-||x - x'||): ranks pairs as HER's L2 reward -||x - g|| does (for ``rank_correlations``)."""

    @staticmethod
    def proximity(x: th.Tensor, x_prime: th.Tensor) -> th.Tensor:
        return th.exp(-th.linalg.vector_norm(x - x_prime, dim=1))


def l2_reward(goals: np.ndarray, references: np.ndarray) -> np.ndarray:
    """HER's reward of the paper, -||x - g||."""
    return -np.linalg.norm(goals - references, axis=1)


def comparison(results: Path, rows: list[str]) -> str:
    """The final metrics (mean ± std (seeds)) of HER with each reward, beside GCSL-NF, per row: HER
    DQN's reward forms from the sweep on the Discrete rows, HER DDPG's default form from the grid on the Box rows."""
    sweep, grid = load_results(results / "her_dqn_learned"), load_results(GRID)
    discrete = {"HER DQN, L2 reward": (grid, "her_dqn"), **{f"HER DQN, p_phi reward ({form})": (sweep, label)
                for label, form in FORMS.items()}, "GCSL-NF": (grid, "gcslnf")}  # fmt: skip
    box = {"HER DDPG, L2 reward": (grid, "her_ddpg"),
           f"HER DDPG, p_phi reward ({FORM_NAMES[DEFAULT_REWARD_FORM]})": (grid, "her_ddpg_learned"),
           "GCSL-NF": (grid, "gcslnf")}  # fmt: skip
    tables = []
    for baseline, columns in (("her_dqn", discrete), ("her_ddpg", box)):  # each table on the rows of its baseline
        chosen = [row for row in rows if baseline in ROWS[row].algorithms]
        if chosen:
            tables.append(table(columns, chosen))
    return "\n\n".join(tables)


def table(columns: dict[str, tuple[Results, str]], rows: list[str]) -> str:
    """A markdown table of each row's final metrics, mean ± std (seeds), per (results, label) column."""
    lines = ["| row | metric | " + " | ".join(columns) + " |", "|---|---|" + "---|" * len(columns)]
    for row in rows:
        for metric in ROWS[row].metrics:
            cells = []
            for loaded, label in columns.values():
                values = finals(loaded, row, label, metric)
                cells.append(f"{values.mean():.3f} ± {values.std():.3f} ({len(values)})" if len(values) else "missing")
            lines.append(f"| {row} | {metric} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def reward_spread(buffer: LearnedRewardHerReplayBuffer, seed: int, pairs: int = SPREAD_PAIRS) -> dict[str, dict[str, float]]:
    """How much each reward form (on one p_phi), and the L2 reward, tells four-room's pairs apart: the standard
    deviation of the reward over pairs of seeded reset states (x, g) whose shortest path is within p_phi's
    threshold of n moves (the path length within which eq. 9 calls a pair near) and beyond it. A reward that is
    nearly constant over far pairs gives HER's Q-learning no more than the sparse reward does about how far a
    goal is."""
    env: Any = gym.make(FOUR_ROOM).unwrapped
    near_length = buffer.distance.threshold * env.step_size
    probes = probe_observations(FOUR_ROOM, pairs, seed=seed)
    x, g, space = probes["achieved_goal"], probes["desired_goal"], env.observation_space["achieved_goal"]
    offsets = np.random.default_rng(seed).uniform(-near_length, near_length, x[: pairs // 2].shape)
    x[: pairs // 2] = np.clip(g[: pairs // 2] + offsets, space.low, space.high)  # half the pairs near each other
    with th.no_grad():
        logits = buffer.distance.logits(th.as_tensor(x, dtype=th.float32), th.as_tensor(g, dtype=th.float32))
    rewards = {form: reward(logits).numpy().ravel() for form, reward in REWARD_FORMS.items()}
    rewards["L2"] = l2_reward(x, g)
    near = env.shortest_path_lengths(x, g) <= near_length
    return {form: {"near": float(r[near].std()), "far": float(r[~near].std()), "far mean": float(r[~near].mean())}
            for form, r in rewards.items()}  # fmt: skip


def draw_row(
    row: str, buffer: LearnedRewardHerReplayBuffer, axes: np.ndarray, l2_ranks: dict[str, float]
) -> dict[str, dict[str, float]]:
    """The p_phi reward and the L2 reward towards the row's marked goal, side by side; on four-room with how
    each ranks the shortest path (the L2 reward's: ``l2_ranks``)."""
    env, reference, kwargs = gym.make(ROWS[row].env_id).unwrapped, REFERENCES[row], GOAL_KWARGS[row]
    learned = goal_map(lambda g, r: buffer.learned_rewards(g, r, None).numpy(), env, reference, 60, **kwargs)
    l2 = goal_map(l2_reward, env, reference, 60, **kwargs)
    label = f"reward {FORM_NAMES[buffer.reward_form]}, p = p_phi(x, g)"
    plot_goal_map(learned, env, reference, axes[0], label, (float(np.nanmin(learned)), 0.0))
    plot_goal_map(l2, env, reference, axes[1], "-||x - g||", (float(np.nanmin(l2)), 0.0))
    titles = [f"{row}: p_phi reward (HER DQN, seed 0)", f"{row}: L2 reward"]
    numbers = {}
    if ROWS[row].env_id == FOUR_ROOM:
        numbers = {"p_phi reward": rank_correlations(buffer.distance, FOUR_ROOM, seed=CURVE_SEED)}
        titles = [f"{title}\nSpearman {ranks['all pairs']:.2f}, local {ranks['local']:.2f}"
                  for title, ranks in zip(titles, (numbers["p_phi reward"], l2_ranks), strict=True)]  # fmt: skip
    for axis, title in zip(axes, titles, strict=True):
        axis.set_title(title, fontsize=9)
    return numbers


def learned_reward_of(model_file: Path, env_id: str) -> LearnedRewardHerReplayBuffer:
    """The learned-reward buffer (p_phi lives in it) of a saved HER DQN (p_phi reward), loaded on its env."""
    model = LearnedRewardDQN.load(model_file, env=DummyVecEnv([lambda: gym.make(env_id)]))
    assert isinstance(model.replay_buffer, LearnedRewardHerReplayBuffer)
    return model.replay_buffer


def kept_model(results: Path, row: str) -> Path:
    """The sweep's kept seed-0 model of the default reward form on ``row``."""
    return results / "her_dqn_learned" / row / f"{row}__her_dqn_learned__seed0.zip"


def spread_table(spread: dict[str, dict[str, float]]) -> str:
    """``reward_spread``'s figures as a markdown table, a row per reward."""
    lines = ["| reward | std, pairs within n steps | std, pairs beyond | mean, pairs beyond |", "|---|---|---|---|"]
    names = {**FORM_NAMES, "L2": "-||x - g|| (L2)"}
    lines += [f"| {names[form]} | {s['near']:.3g} | {s['far']:.3g} | {s['far mean']:.3g} |" for form, s in spread.items()]
    return "\n".join(lines)


def heatmaps(
    buffers: dict[str, LearnedRewardHerReplayBuffer], path: Path, l2_ranks: dict[str, float]
) -> dict[str, dict[str, float]]:
    """Each row's p_phi reward (``buffers``: its kept seed-0 model's) and the L2 reward towards the marked goal."""
    numbers: dict[str, dict[str, float]] = {}
    figure, axes = plt.subplots(len(buffers), 2, figsize=(8.8, 4 * len(buffers)), squeeze=False)
    for (row, buffer), row_axes in zip(buffers.items(), axes, strict=True):
        numbers.update(draw_row(row, buffer, row_axes, l2_ranks))
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return numbers


def write_page(path: Path, title: str, caption: str, tables: str) -> None:
    """A results page: its title, its caption with the versions, its tables; printed as well."""
    text = f"# {title} ({Path(__file__).name})\n\n{caption}; {versions_line()}.\n\n{tables}\n"
    path.write_text(text)
    print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--rows", nargs="+", default=list(LEARNED_REWARD_ROWS), choices=list(ROWS))
    args = parser.parse_args()
    configure_torch_for_small_networks(1)
    args.results.mkdir(parents=True, exist_ok=True)
    write_page(args.results / "comparison.md", "HER rewarded by p_phi", "Final distances to the goal, mean ± std "
               "(seeds), of HER with the paper's L2 reward, HER DDPG rewarded by p_phi and GCSL-NF (the grid, "
               "`reproduction/grid/results`) and of HER DQN rewarded by p_phi in each form "
               "(`reproduction/benchmarks/sweep.py --algo "
               "her_dqn_learned`)", comparison(args.results, args.rows))  # fmt: skip
    figures_file = args.results / "figures.json"
    figures = json.loads(figures_file.read_text()) if figures_file.exists() else {}
    numbers = figures.setdefault("four_room_spearman", {})
    numbers["L2 reward"] = rank_correlations(L2Proximity(), FOUR_ROOM, seed=CURVE_SEED)
    buffers = {row: learned_reward_of(kept_model(args.results, row), ROWS[row].env_id)
               for row in REFERENCES if kept_model(args.results, row).exists()}  # fmt: skip
    if len(buffers) == len(REFERENCES):  # a figure with every row's panels, or none
        numbers.update(heatmaps(buffers, DOCS / "learned_reward_heatmaps.png", numbers["L2 reward"]))
    if "four_room" in buffers:
        spread = reward_spread(buffers["four_room"], seed=CURVE_SEED)
        figures["four_room_reward_spread"] = spread
        write_page(args.results / "reward_spread.md", "How each reward tells four-room's pairs apart", "The standard "
                   f"deviation of each reward over {SPREAD_PAIRS} pairs of reset states (in half of them x within n = 5 "
                   "moves of g per coordinate), each form on the p_phi of the default form's kept seed-0 model",
                   spread_table(spread))  # fmt: skip
    missing = [row for row in REFERENCES if row not in buffers]
    if missing:
        print(f"no kept seed-0 model of {', '.join(missing)} in {args.results}: the heatmaps and p_phi's ranks (and "
              "without four-room's, the reward spread) already written are left as they are")  # fmt: skip
    figures_file.write_text(json.dumps(figures, indent=2) + "\n")
    print(json.dumps(numbers, indent=2))


if __name__ == "__main__":
    main()
