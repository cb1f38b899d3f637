"""GCSL's continuous policy: a deterministic actor only (no critic), trained by regression."""

from __future__ import annotations

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import Schedule

from sb3_gcslnf.common.policies import GoalConditionedPolicy, mlp


class GoalActorPolicy(GoalConditionedPolicy):
    """Deterministic actor pi(s, g) in [-1, 1] (tanh; SB3 rescales to the action bounds)."""

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Box, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, squash_output=True, **kwargs)
        inputs = self.observation_dim + self.goal_dim
        self.actor = mlp(inputs, spaces.flatdim(action_space), self.net_arch, self.activation_fn, squash=True)
        self.optimizer = self._make_optimizer(self.actor, lr_schedule)

    def _predict(self, observation: dict[str, th.Tensor], deterministic: bool = True) -> th.Tensor:
        return self.actor(self._state_desired_goal(observation))
