"""sb3_gcslnf: GCSL-NF and its baselines as a Stable-Baselines3 plugin."""

from sb3_gcslnf.common.distance import GoalDistance, LearnedDistance
from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer
from sb3_gcslnf.common.evaluation import evaluate_final_distance
from sb3_gcslnf.envs import register_envs
from sb3_gcslnf.gcslnf import GCSLNF

register_envs()

__version__ = "0.1.0"

__all__ = ["GCSLNF", "EpisodeReplayBuffer", "GoalDistance", "LearnedDistance", "evaluate_final_distance", "__version__"]
