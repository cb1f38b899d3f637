"""The HER baselines: SB3's own DQN / DDPG with ``HerReplayBuffer`` and the paper's settings, and the extra
columns beside the paper's: SB3's DQN and sb3-contrib's TQC with ``HerReplayBuffer`` and rl-zoo3's settings."""

from sb3_gcslnf.her.her import (
    her_ddpg_kwargs,
    her_dqn_kwargs,
    her_dqn_tuned_kwargs,
    her_tqc_kwargs,
    make_her_ddpg,
    make_her_dqn,
    make_her_dqn_tuned,
    make_her_tqc,
)

__all__ = [
    "her_ddpg_kwargs",
    "her_dqn_kwargs",
    "her_dqn_tuned_kwargs",
    "her_tqc_kwargs",
    "make_her_ddpg",
    "make_her_dqn",
    "make_her_dqn_tuned",
    "make_her_tqc",
]
