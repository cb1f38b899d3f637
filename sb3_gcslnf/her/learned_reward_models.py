"""SB3's DQN, DDPG, SAC and sb3-contrib's TQC that save p_phi with the model when their replay buffer is a
``LearnedRewardHerReplayBuffer``, and log its loss; with any other buffer they are SB3's classes with their inputs
checked (``CheckedInputs``). SB3's own classes with that buffer warn when saved, naming the class to use instead."""

from __future__ import annotations

from sb3_contrib import TQC
from stable_baselines3 import DDPG, DQN, SAC
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

from sb3_gcslnf.her.checked_models import CheckedInputs
from sb3_gcslnf.her.learned_reward import SAVING_P_PHI, LearnedRewardHerReplayBuffer


class LearnedRewardSaving(CheckedInputs, OffPolicyAlgorithm):
    """Adds p_phi and its optimizer to what ``save`` writes and ``load`` restores, and p_phi's loss to the logs
    (``train/loss_distance``)."""

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        if isinstance(self.replay_buffer, LearnedRewardHerReplayBuffer):
            state_dicts = [*state_dicts, "replay_buffer.distance", "replay_buffer.distance.optimizer"]
        return state_dicts, variables

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        super().train(gradient_steps, batch_size)
        buffer = self.replay_buffer
        if isinstance(buffer, LearnedRewardHerReplayBuffer) and buffer.distance_loss is not None:
            self.logger.record("train/loss_distance", buffer.distance_loss)


class LearnedRewardDQN(LearnedRewardSaving, DQN):
    """SB3's DQN; p_phi saved with it under ``LearnedRewardHerReplayBuffer``."""


class LearnedRewardDDPG(LearnedRewardSaving, DDPG):
    """SB3's DDPG; p_phi saved with it under ``LearnedRewardHerReplayBuffer``."""


class LearnedRewardSAC(LearnedRewardSaving, SAC):
    """SB3's SAC; p_phi saved with it under ``LearnedRewardHerReplayBuffer``."""


class LearnedRewardTQC(LearnedRewardSaving, TQC):
    """sb3-contrib's TQC; p_phi saved with it under ``LearnedRewardHerReplayBuffer``."""


# SB3's class -> the one that saves p_phi (the zoo trains these, so a learned reward's p_phi is saved); the buffer
# reads it to name the class a model that does not save p_phi should be
SAVING_P_PHI.update({DQN: LearnedRewardDQN, DDPG: LearnedRewardDDPG, SAC: LearnedRewardSAC, TQC: LearnedRewardTQC})
