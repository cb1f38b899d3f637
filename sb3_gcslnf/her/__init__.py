"""The HER baselines: SB3's own DQN / DDPG with ``HerReplayBuffer`` and the paper's settings, and the extra
columns beside the paper's: SB3's DQN and sb3-contrib's TQC with ``HerReplayBuffer`` and rl-zoo3's settings, and
HER DQN / DDPG rewarded by the learned distance p_phi (``LearnedRewardHerReplayBuffer``)."""

from sb3_gcslnf.her.her import (
    her_ddpg_kwargs,
    her_ddpg_learned_reward_kwargs,
    her_dqn_kwargs,
    her_dqn_learned_reward_kwargs,
    her_dqn_tuned_kwargs,
    her_tqc_kwargs,
    her_tqc_reach_kwargs,
    make_her_ddpg,
    make_her_ddpg_learned_reward,
    make_her_dqn,
    make_her_dqn_learned_reward,
    make_her_dqn_tuned,
    make_her_tqc,
    with_learned_reward,
)
from sb3_gcslnf.her.learned_reward import REWARD_FORMS, LearnedRewardHerReplayBuffer
from sb3_gcslnf.her.learned_reward_models import LearnedRewardDDPG, LearnedRewardDQN, LearnedRewardSAC, LearnedRewardTQC

__all__ = [
    "REWARD_FORMS",
    "LearnedRewardDDPG",
    "LearnedRewardDQN",
    "LearnedRewardHerReplayBuffer",
    "LearnedRewardSAC",
    "LearnedRewardTQC",
    "her_ddpg_kwargs",
    "her_ddpg_learned_reward_kwargs",
    "her_dqn_kwargs",
    "her_dqn_learned_reward_kwargs",
    "her_dqn_tuned_kwargs",
    "her_tqc_kwargs",
    "her_tqc_reach_kwargs",
    "make_her_ddpg",
    "make_her_ddpg_learned_reward",
    "make_her_dqn",
    "make_her_dqn_learned_reward",
    "make_her_dqn_tuned",
    "make_her_tqc",
    "with_learned_reward",
]
