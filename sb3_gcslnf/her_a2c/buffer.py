"""HER A2C's replay buffer: the TD transitions with log mu(a_t | s_t, g) of the policy that took each action."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecNormalize

from sb3_gcslnf.common.goal_transitions import GoalTransitionBuffer, GoalTransitions, RewardFunction

#: ``info`` key through which HER A2C hands the buffer log mu(a_t | s_t, g) of the action it took
BEHAVIOUR_LOG_PROB = "behaviour_log_prob"


class HerA2CReplayBuffer(GoalTransitionBuffer):
    """``GoalTransitionBuffer`` that stores each action's behaviour log-probability (``info[BEHAVIOUR_LOG_PROB]``,
    0 where absent) and returns it with the transitions, for eq. 15's importance ratios. The parameters are
    ``EpisodeReplayBuffer``'s."""

    def __init__(self, buffer_size: int, observation_space: spaces.Dict, action_space: spaces.Space, *args, **kwargs):
        super().__init__(buffer_size, observation_space, action_space, *args, **kwargs)
        self.behaviour_log_probs = np.zeros((self.buffer_size, self.n_envs), dtype=np.float32)

    def add(self, obs, next_obs, action, reward, done, infos: list[dict[str, Any]]) -> None:
        position = self.pos
        super().add(obs, next_obs, action, reward, done, infos)
        self.behaviour_log_probs[position] = [info.get(BEHAVIOUR_LOG_PROB, 0.0) for info in infos]

    def sample_goal_transitions(
        self, batch_size: int, relabel_fraction: float, reward_function: RewardFunction, env: VecNormalize | None = None
    ) -> GoalTransitions:
        index = self.sample_transitions(batch_size)
        transitions = self._goal_transitions(index, relabel_fraction, reward_function, env)
        behaviour = self.to_torch(self.behaviour_log_probs[index.position, index.env], copy=False)
        return transitions._replace(behaviour_log_probs=behaviour)
