"""Final distances of a random and of a simple scripted policy on every environment.

They bracket what a learner should reach: a learned policy should beat the
random one and (where the scripted one is near-optimal) come close to it.
Scripted policies: straight line to the goal for the point masses (blind to
walls and the disc, so it stalls at them), straight line using the true pose
for LiDAR, push-then-return for pushing, a PD controller for the cars and
proportional control for Fetch (Push: get behind the block, then push).

    python benchmarks/envs_bounds.py [--episodes 100] [--seed 0]

Prints a markdown table and writes it to benchmarks/results/envs_bounds.md.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import platform
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import ENVIRONMENTS
from sb3_gcslnf.envs.lidar_nav import BACKWARD, FORWARD, STAY, TURN_LEFT, TURN_RIGHT
from sb3_gcslnf.envs.lidar_scan import cast_rays
from sb3_gcslnf.envs.point_mass import DOWN, LEFT, RIGHT, UP

if "torch" in sys.modules:
    sys.modules["torch"].set_num_threads(1)

RESULTS = Path(__file__).parent / "results" / "envs_bounds.md"


def move_towards(delta: np.ndarray, tolerance: float) -> int:
    """The point-mass move along the axis with the larger remaining offset (STAY when close)."""
    axis = int(np.argmax(np.abs(delta)))
    if abs(delta[axis]) < tolerance:
        return int(STAY)
    if axis == 0:
        return RIGHT if delta[0] > 0 else LEFT
    return UP if delta[1] > 0 else DOWN


def straight_line(env, obs) -> int:
    return move_towards(obs["desired_goal"] - obs["achieved_goal"], env.step_size / 2)


def lidar_straight_line(env, obs) -> int:
    """Drive along an axis towards the goal position using the true pose (the larger offset first,
    the other when an obstacle blocks it), then turn to the goal heading."""
    delta = env.goal_position - env.position
    headings = [(0 if delta[axis] > 0 else 2) + axis for axis in np.argsort(-np.abs(delta)) if abs(delta[axis]) > env.move_step / 2]
    clear = [h for h in headings if cast_rays(env.position, env.heading_of(h), env.obstacles, env.bounds)[0] > env.move_step]
    wanted = (clear or headings or [env.goal_heading_index])[0]
    turn = (wanted - env.heading_index) % 4
    if headings and turn in (0, 2):
        return FORWARD if turn == 0 else BACKWARD
    return {0: STAY, 1: TURN_LEFT, 2: TURN_LEFT, 3: TURN_RIGHT}[turn]


def push_then_return(env, obs) -> int:
    """Push the puck along x, then along y, from behind; then bring the end effector to its goal."""
    ee, puck, goal = obs["observation"][:2], obs["observation"][2:], obs["desired_goal"]
    tolerance = env.step_size / 2
    for axis in (0, 1):
        offset = goal[2 + axis] - puck[axis]
        if abs(offset) > tolerance:
            return get_behind_and_push(env, ee, puck, axis, np.sign(offset), offset)
    delta = goal[:2] - ee
    action = move_towards(delta, tolerance)
    if action != STAY and env.touches_puck(ee + env.step_size * MOVE_VECTORS[action], puck):
        return step_aside(env, ee, puck, other_axis=1 if MOVE_VECTORS[action][0] else 0)
    return action


MOVE_VECTORS = {UP: np.array([0, 1]), DOWN: np.array([0, -1]), LEFT: np.array([-1, 0]), RIGHT: np.array([1, 0])}


def get_behind_and_push(env, ee, puck, axis: int, direction: float, offset: float) -> int:
    """Reach the spot behind the puck (seen along ``direction`` on ``axis``) without touching it, then push."""
    half, tolerance, other = env.puck_size / 2, env.step_size / 2, 1 - axis
    behind_spot = puck.copy()
    behind_spot[axis] -= direction * (half + 0.03)
    behind_spot = np.clip(behind_spot, -env.bound, env.bound)
    if np.max(np.abs(ee - behind_spot)) < tolerance:
        return move_towards(np.eye(2)[axis] * offset, 0.0)
    if direction * (ee[axis] - behind_spot[axis]) <= tolerance:  # already on the back side
        return move_towards(behind_spot - ee, 0.0)
    if abs(ee[other] - puck[other]) < half + 0.03:  # in the puck's lane: leave it sideways
        return step_aside(env, ee, puck, other)
    return move_towards(-direction * np.eye(2)[axis], 0.0)  # go round to the back side


def step_aside(env, ee, puck, other_axis: int) -> int:
    """Move along ``other_axis`` away from the puck's centre, to the side where the map leaves room to pass."""
    side = 1.0 if ee[other_axis] >= puck[other_axis] else -1.0
    if abs(puck[other_axis] + side * (env.puck_size / 2 + 0.05)) > env.bound:
        side = -side
    return move_towards(side * np.eye(2)[other_axis], 0.0)


def car_pd(env, obs, kp: float = 4.0, kd: float = 4.0) -> np.ndarray:
    """Acceleration kp * (goal - position) - kd * velocity, as gas (+) and brake (-) pedals."""
    state, goal = obs["observation"], obs["desired_goal"]
    accel = kp * (goal[:2] - state[:2]) - kd * state[2:]
    u = np.clip(accel / env.max_accel, -1.0, 1.0)
    return np.concatenate([u, -u]).astype(np.float32)  # max_accel * (gas - brake) / 2 = accel


def fetch_reach(env, obs) -> np.ndarray:
    return np.append(np.clip(10.0 * (obs["desired_goal"] - obs["observation"][:3]), -1, 1), 0.0).astype(np.float32)


def fetch_push(env, obs) -> np.ndarray:
    """Rise, fly to behind the block (seen from the goal), descend, push towards the goal."""
    gripper, block, goal = obs["observation"][:3], obs["observation"][3:6], obs["desired_goal"]
    direction = (goal - block)[:2]
    if np.linalg.norm(direction) < 0.015:  # close enough: hold still
        return np.array([0.0, 0.0, 0.0, -1.0], dtype=np.float32)
    direction /= np.linalg.norm(direction)
    behind = block[:2] - 0.06 * direction
    if np.linalg.norm(gripper[:2] - behind) > 0.02:
        hover = block[2] + 0.05  # rise first, then fly over to the spot behind the block
        target = np.append(gripper[:2] if gripper[2] < hover - 0.02 else behind, hover)
    elif gripper[2] > block[2] + 0.01:
        target = np.append(behind, block[2])
    else:
        target = np.append(goal[:2] - 0.045 * direction, block[2])
    return np.append(np.clip(10.0 * (target - gripper), -1, 1), -1.0).astype(np.float32)


SCRIPTED = {
    "PointMass": ("straight line", straight_line),
    "PointMassObstacle": ("straight line", straight_line),
    "FourRoom": ("straight line", straight_line),
    "LidarNav": ("straight line (true pose)", lidar_straight_line),
    "Pusher": ("push then return", push_then_return),
    "CarPointMass": ("PD controller", car_pd),
    "CarFourRoom": ("PD controller", car_pd),
    "FetchReach": ("P controller", fetch_reach),
    "FetchPush": ("behind, then push", fetch_push),
}


def run_episodes(env_id: str, policy, episodes: int, seed: int) -> dict[str, np.ndarray]:
    """Final-step distances (``distance`` and every ``*_distance`` info key) of each episode."""
    env = gym.make(env_id)
    env.action_space.seed(seed)
    finals: dict[str, list[float]] = {}
    for episode in range(episodes):
        obs, info = env.reset(seed=seed + episode)
        done = False
        while not done:
            action = env.action_space.sample() if policy is None else policy(env.unwrapped, obs)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        for key, value in info.items():
            if key == "distance" or key.endswith("_distance"):
                finals.setdefault(key, []).append(value)
    env.close()
    return {key: np.array(values) for key, values in finals.items()}


def versions() -> str:
    names = ["gymnasium", "stable-baselines3", "numpy", "gymnasium-robotics", "mujoco", "sb3-gcslnf"]
    found = []
    for name in names:
        try:
            found.append(f"{name} {importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"python {platform.python_version()}, " + ", ".join(found)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()

    rows = ["| env | T | policy | distance | other distances |", "|---|---|---|---|---|"]
    started = time.time()
    for env_id, (_, horizon) in ENVIRONMENTS.items():
        name = env_id.split("/")[1].removesuffix("-v0")
        label, scripted = SCRIPTED[name]
        for policy_name, policy in [("random", None), (label, scripted)]:
            try:
                finals = run_episodes(env_id, policy, args.episodes, args.seed)
            except ImportError as error:
                rows.append(f"| {name} | {horizon} | {policy_name} | skipped: {error} | |")
                break
            cell = lambda key: f"{finals[key].mean():.3f} ± {finals[key].std():.3f}"  # noqa: E731
            others = "; ".join(f"{key.removesuffix('_distance')} {cell(key)}" for key in finals if key != "distance")
            rows.append(f"| {name} | {horizon} | {policy_name} | {cell('distance')} | {others} |")
            print(rows[-1], flush=True)
    table = "\n".join(rows)
    header = (
        "# Environment bounds: final distance to the goal\n\n"
        f"Mean ± std over {args.episodes} episodes (reset seeds {args.seed}..{args.seed + args.episodes - 1}, "
        f"random actions from `action_space.seed({args.seed})`), measured at the last step of the horizon T.\n"
        "`distance` is the goal-space L2 distance (LiDAR: between scans); the other columns are the physical "
        "distances of the paper's tables (LiDAR position in map units / 100, orientation in radians).\n\n"
        f"Versions: {versions()}.\n"
        f"Generated by `python benchmarks/envs_bounds.py --episodes {args.episodes} --seed {args.seed}` "
        f"in {time.time() - started:.0f} s.\n\n"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(header + table + "\n")
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
