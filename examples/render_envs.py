"""Write one picture per environment to docs/ (the paper's figure 4, plus the continuous envs).

Each picture shows the map after a few random steps from a seeded reset: walls
and obstacles grey, the agent red, its goal a green star (LiDAR: beams blue,
headings as short ticks; pushing: puck blue, the puck's goal pale green).

    python examples/render_envs.py [--out docs] [--seed SEED]
"""

from __future__ import annotations

import argparse
import os
import zlib
from pathlib import Path

import gymnasium as gym
import numpy as np

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import ENVIRONMENTS

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering for the Fetch envs

DEFAULT_SEED = 3
FIGURE_SEEDS = {"sb3_gcslnf/LidarNav-v0": 1}  # a goal in the open, away from the agent at the centre


def write_png(path: Path, image: np.ndarray) -> None:
    """A minimal RGB PNG writer (no imaging dependency)."""
    height, width, _ = image.shape
    raw = b"".join(b"\x00" + image[row].tobytes() for row in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return len(data).to_bytes(4, "big") + body + zlib.crc32(body).to_bytes(4, "big")

    header = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes([8, 2, 0, 0, 0])
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def render_env(env_id: str, seed: int, n_steps: int = 5) -> np.ndarray:
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=seed)
    env.action_space.seed(seed)
    for _ in range(n_steps):
        env.step(env.action_space.sample())
    image = np.array(env.render(), dtype=np.uint8)
    env.close()
    image[[0, -1], :] = image[:, [0, -1]] = 0  # a black frame marks the map's border
    return image


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs"))
    parser.add_argument("--seed", type=int, default=None, help="one reset seed for every env")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for env_id, entry in ENVIRONMENTS.items():
        try:
            seed = args.seed if args.seed is not None else FIGURE_SEEDS.get(env_id, DEFAULT_SEED)
            image = render_env(env_id, seed)
        except ImportError as error:
            if entry.extra is None:
                raise
            print(f"skipped {env_id}: {error}")
            continue
        path = args.out / f"{entry.name}.png"
        write_png(path, image)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
