"""Can a network steer from LiDAR scans at all? Behaviour cloning of the scripted LiDAR policy.

Every goal-conditioned agent here ends the LiDAR row at the random policy's position distance (1.03). This
probe asks whether that is the algorithms or the observation. It records ``--episodes`` episodes of the
scripted straight-line policy (which reads the true pose), then trains the paper's [400, 300] SiLU network by
cross-entropy to predict the scripted action from two inputs:

- ``scans``: concat(scan, goal scan), what every agent of the LiDAR row sees;
- ``poses``: concat(x, y, cos h, sin h) of agent and goal (map units / 100), a control that needs no localisation.

Each classifier then drives greedily for 100 episodes (reset seeds 10_000 + i); the table gives held-out action
accuracy and the final position and orientation distances, beside the random and scripted policies.

    python benchmarks/probes/lidar_imitation.py --episodes 1000 --steps 5000 --seed 0

Writes benchmarks/results/lidar_imitation.{md,json}.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch as th
import torch.nn.functional as F

from sb3_gcslnf import configure_torch_for_small_networks
from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH, mlp
from sb3_gcslnf.envs.lidar_nav import LidarNavEnv, lidar_straight_line
from sb3_gcslnf.envs.rollout import play_episodes, run_episodes
from sb3_gcslnf.experiments.spec import CURVE_SEED
from sb3_gcslnf.instruments.versions import versions_line

ENV = "sb3_gcslnf/LidarNav-v0"
RESULTS = Path(__file__).parents[1] / "results" / "lidar_imitation"
EVAL_SEED = CURVE_SEED  # the grid's curve episodes


def pose_features(env: LidarNavEnv) -> np.ndarray:
    """(x, y, cos h, sin h) of the agent and of the goal, positions in units of ``length_scale``."""
    heading, goal_heading = env.heading, env.goal_heading
    return np.concatenate([env.position / env.length_scale, [np.cos(heading), np.sin(heading)],
                           env.goal_position / env.length_scale, [np.cos(goal_heading), np.sin(goal_heading)]])  # fmt: skip


def features(env: LidarNavEnv, obs: dict[str, np.ndarray], inputs: str) -> np.ndarray:
    return np.concatenate([obs["observation"], obs["desired_goal"]]) if inputs == "scans" else pose_features(env)


def scripted_dataset(episodes: int) -> dict[str, np.ndarray]:
    """Both input kinds and the scripted action of every step of ``episodes`` episodes (reset seeds 0..)."""
    rows: dict[str, list] = {"scans": [], "poses": [], "action": []}

    def recorded(env: LidarNavEnv, obs: dict[str, np.ndarray]) -> int:
        """The scripted action, with both input kinds of the state it acts in (the pose is the env's now)."""
        action = lidar_straight_line(env, obs)
        for inputs in ("scans", "poses"):
            rows[inputs].append(features(env, obs, inputs))
        rows["action"].append(action)
        return action

    for _ in play_episodes(ENV, recorded, episodes, 0):
        pass
    return {key: np.asarray(value, dtype=np.float32 if key != "action" else np.int64) for key, value in rows.items()}


def train_classifier(x: np.ndarray, y: np.ndarray, steps: int, seed: int) -> th.nn.Module:
    th.manual_seed(seed)
    net = mlp(x.shape[1], 5, DEFAULT_NET_ARCH, th.nn.SiLU)
    optimizer = th.optim.Adam(net.parameters(), lr=1e-3)
    x_t, y_t = th.as_tensor(x), th.as_tensor(y)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        rows = th.as_tensor(rng.integers(len(x), size=256))
        loss = F.cross_entropy(net(x_t[rows]), y_t[rows])
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    return net


def drive(net: th.nn.Module | None, inputs: str, episodes: int = 100) -> dict[str, float]:
    """Mean final position / orientation distance of the greedy classifier (None: the scripted policy)."""

    def classifier(env: LidarNavEnv, obs: dict[str, np.ndarray]) -> int:
        with th.no_grad():
            return int(net(th.as_tensor(features(env, obs, inputs), dtype=th.float32)[None]).argmax())

    finals = run_episodes(ENV, lidar_straight_line if net is None else classifier, episodes, EVAL_SEED)
    return {key: float(finals[key].mean()) for key in ("position_distance", "orientation_distance")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--episodes", type=int, default=1000, help="scripted episodes to imitate")
    parser.add_argument("--steps", type=int, default=5000, help="gradient steps of batch 256 per classifier")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    configure_torch_for_small_networks()
    data = scripted_dataset(args.episodes)
    split = int(0.9 * len(data["action"]))
    results = {"scripted policy": {"held_out_accuracy": 1.0, **drive(None, "poses")}}
    for inputs in ("scans", "poses"):
        net = train_classifier(data[inputs][:split], data["action"][:split], args.steps, args.seed)
        with th.no_grad():
            predicted = net(th.as_tensor(data[inputs][split:])).argmax(1).numpy()
        accuracy = float(np.mean(predicted == data["action"][split:]))
        results[f"cloned from {inputs}"] = {"held_out_accuracy": accuracy, **drive(net, inputs)}
    lines = [
        "# Behaviour cloning of the scripted LiDAR policy",
        "",
        f"Generated by `python benchmarks/probes/lidar_imitation.py --episodes {args.episodes} --steps {args.steps} "
        f"--seed {args.seed}`; {len(data['action'])} scripted steps, 90% for training; 100 greedy episodes per row. "
        "The random policy ends at position 1.029, orientation 1.571 (`benchmarks/results/envs_bounds.md`).",
        "",
        versions_line(),
        "",
        "| policy | held-out action accuracy | final position distance | final orientation distance |",
        "|---|---|---|---|",
    ]
    lines += [f"| {name} | {r['held_out_accuracy']:.3f} | {r['position_distance']:.3f} | {r['orientation_distance']:.3f} |"
              for name, r in results.items()]  # fmt: skip
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.with_suffix(".md").write_text("\n".join(lines) + "\n")
    RESULTS.with_suffix(".json").write_text(json.dumps({"args": vars(args), "results": results}, indent=2) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
