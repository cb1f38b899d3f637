"""sb3_gcslnf: GCSL-NF and its baselines as a Stable-Baselines3 plugin."""

from sb3_gcslnf.envs import register_envs

register_envs()

__version__ = "0.1.0"
