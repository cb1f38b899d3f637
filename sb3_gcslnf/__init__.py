"""sb3_gcslnf: GCSL-NF and its baselines as a Stable-Baselines3 plugin."""

from sb3_gcslnf.common.distance import GoalDistance, LearnedDistance
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.evaluation import evaluate_final_distance
from sb3_gcslnf.common.initial_bias import apply_initial_bias
from sb3_gcslnf.common.simclr_distance import SimCLRTTDistance
from sb3_gcslnf.common.successor_distance import SuccessorDistance
from sb3_gcslnf.crl import ContrastiveRL
from sb3_gcslnf.envs import register_envs
from sb3_gcslnf.gcsl import GCSL
from sb3_gcslnf.gcslnf import GCSLNF
from sb3_gcslnf.her import make_her_ddpg, make_her_dqn
from sb3_gcslnf.her_a2c import HerA2C
from sb3_gcslnf.wgcsl import WGCSL

register_envs()

__version__ = "0.1.0"

__all__ = [
    "GCSL",
    "GCSLNF",
    "WGCSL",
    "ContrastiveRL",
    "EpisodeReplayBuffer",
    "GoalDistance",
    "HerA2C",
    "LearnedDistance",
    "SimCLRTTDistance",
    "SuccessorDistance",
    "__version__",
    "apply_initial_bias",
    "evaluate_final_distance",
    "make_her_ddpg",
    "make_her_dqn",
]
