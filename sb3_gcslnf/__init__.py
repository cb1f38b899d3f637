"""sb3_gcslnf: GCSL-NF and its baselines as a Stable-Baselines3 plugin."""

from pathlib import Path

from sb3_gcslnf.algorithms import ALGORITHMS, AlgorithmEntry
from sb3_gcslnf.common.checkpoints import load_latest_checkpoint
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.evaluation import evaluate_final_distance
from sb3_gcslnf.common.initial_bias import apply_initial_bias
from sb3_gcslnf.common.torch_settings import configure_torch_for_small_networks
from sb3_gcslnf.crl import ContrastiveRL
from sb3_gcslnf.distances import DISTANCES, GoalDistance, LearnedDistance, SimCLRTTDistance, SuccessorDistance
from sb3_gcslnf.envs import ENVIRONMENTS, register_envs
from sb3_gcslnf.gcsl import GCSL
from sb3_gcslnf.gcslnf import GCSLNF
from sb3_gcslnf.her import (
    LearnedRewardHerReplayBuffer,
    make_her_ddpg,
    make_her_ddpg_learned_reward,
    make_her_dqn,
    make_her_dqn_learned_reward,
    make_her_dqn_tuned,
    make_her_tqc,
)
from sb3_gcslnf.her_a2c import HerA2C
from sb3_gcslnf.wgcsl import WGCSL

register_envs()

__version__ = (Path(__file__).parent / "version.txt").read_text().strip()

__all__ = [
    "ALGORITHMS",
    "DISTANCES",
    "ENVIRONMENTS",
    "GCSL",
    "GCSLNF",
    "WGCSL",
    "AlgorithmEntry",
    "ContrastiveRL",
    "EpisodeReplayBuffer",
    "GoalDistance",
    "HerA2C",
    "LearnedDistance",
    "LearnedRewardHerReplayBuffer",
    "SimCLRTTDistance",
    "SuccessorDistance",
    "__version__",
    "apply_initial_bias",
    "configure_torch_for_small_networks",
    "evaluate_final_distance",
    "load_latest_checkpoint",
    "make_her_ddpg",
    "make_her_ddpg_learned_reward",
    "make_her_dqn",
    "make_her_dqn_learned_reward",
    "make_her_dqn_tuned",
    "make_her_tqc",
]
