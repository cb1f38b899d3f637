"""The paper's HER baselines: SB3's own DQN / DDPG with ``HerReplayBuffer`` and the paper's settings."""

from sb3_gcslnf.her.her import her_ddpg_kwargs, her_dqn_kwargs, make_her_ddpg, make_her_dqn

__all__ = ["her_ddpg_kwargs", "her_dqn_kwargs", "make_her_ddpg", "make_her_dqn"]
