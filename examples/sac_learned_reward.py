"""SB3's SAC with HER rewarded by the learned distance p_phi instead of the env's reward, on any goal env with Box
actions: the package's LearnedRewardHerReplayBuffer (SB3's relabelling; every reward, original or relabelled, is
log p_phi(achieved goal, goal), p_phi trained online on the buffer's finished episodes), so the env's own reward is
never read. LearnedRewardSAC is SB3's SAC that also saves p_phi with the model (and logs its loss); SB3's own SAC
takes the buffer too, but warns on save that p_phi is not in the file.

    python examples/sac_learned_reward.py [--env sb3_gcslnf/CarPointMass-v0] [--steps 20000] [--episodes 50] [--seed 0]
    python examples/sac_learned_reward.py --env PointMaze_UMaze-v3 --steps 90000   # with gymnasium-robotics
"""

from __future__ import annotations

import argparse
import tempfile
import warnings
from pathlib import Path

import gymnasium as gym

import sb3_gcslnf  # noqa: F401  # registers the package's envs
from sb3_gcslnf import LearnedRewardHerReplayBuffer, configure_torch_for_small_networks, evaluate_final_distance
from sb3_gcslnf.extras import require
from sb3_gcslnf.her import LearnedRewardSAC


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="sb3_gcslnf/CarPointMass-v0", help="a goal env id with Box actions")
    parser.add_argument("--steps", type=int, default=20_000, help="env steps of training")
    parser.add_argument("--episodes", type=int, default=50, help="greedy episodes of evaluation")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    configure_torch_for_small_networks(1)  # one thread, denormals flushed: the fast settings for these networks
    if args.env not in gym.registry:  # gymnasium-robotics' ids (PointMaze_UMaze-v3, FetchReach-v4, ...)
        gym.register_envs(require("gymnasium_robotics", "robotics"))
    warnings.filterwarnings("ignore", message=".*reports no \\*distance in info")  # gymnasium-robotics': from the goals
    env = gym.make(args.env)
    model = LearnedRewardSAC(
        "MultiInputPolicy",
        env,
        replay_buffer_class=LearnedRewardHerReplayBuffer,  # reward_form="log_proximity", p_phi's threshold 5 steps
        learning_starts=2 * env.spec.max_episode_steps,  # HER samples finished episodes only
        seed=args.seed,
    )
    model.learn(args.steps)
    loss = model.replay_buffer.distance_loss  # of p_phi's last gradient step (None before two finished episodes)
    with tempfile.TemporaryDirectory() as folder:  # p_phi travels with the model
        model.save(Path(folder) / "sac_p_phi")
        model = LearnedRewardSAC.load(Path(folder) / "sac_p_phi", env=env)
    final = evaluate_final_distance(model, gym.make(args.env), n_episodes=args.episodes, seed=1000)
    success = f", success rate {final['is_success'].mean():.2f}" if "is_success" in final else ""
    print(
        f"SAC + HER rewarded by p_phi on {args.env}, {args.steps} env steps: final distance "
        f"{final['distance'].mean():.3f} +- {final['distance'].std():.3f}{success} over {args.episodes} greedy episodes; "
        f"p_phi's last loss {loss if loss is None else round(loss, 3)}"
    )


if __name__ == "__main__":
    main()
