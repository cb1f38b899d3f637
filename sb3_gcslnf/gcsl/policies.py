"""GCSL's policies: a softmax policy for Discrete actions, a deterministic actor for Box; each imitates
hindsight tuples with its own loss."""

from __future__ import annotations

from typing import ClassVar

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule

from sb3_gcslnf.common.episode_buffer import HindsightSamples
from sb3_gcslnf.common.policies import ActionSpaceSelector, GoalConditionedPolicy, SoftmaxGoalPolicy
from sb3_gcslnf.gcsl.losses import gcsl_loss_continuous, gcsl_loss_discrete


class GCSLSoftmaxPolicy(SoftmaxGoalPolicy):
    """pi(a | s, g) = softmax(logits), trained by cross entropy; acts greedily (argmax).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    def imitation_loss(self, hindsight: HindsightSamples) -> th.Tensor:
        return gcsl_loss_discrete(self.action_logits(hindsight.observations, hindsight.goals), hindsight.actions)


class GCSLActorPolicy(GoalConditionedPolicy):
    """Deterministic actor pi(s, g) in [-1, 1] (tanh; SB3 rescales to the action bounds), trained by regression.

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Box, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, squash_output=True, **kwargs)
        self.actor = self._mlp(self.observation_dim + self.goal_dim, spaces.flatdim(action_space), squash=True)
        self.optimizer = self._make_optimizer(self.actor, lr_schedule)

    def imitation_loss(self, hindsight: HindsightSamples) -> th.Tensor:
        return gcsl_loss_continuous(self.actor(self.state_goal(hindsight.observations, hindsight.goals)), hindsight.actions)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self.actor(self._state_desired_goal(observation))


GCSLPolicy = GCSLSoftmaxPolicy | GCSLActorPolicy


class MultiInputPolicy(ActionSpaceSelector):
    """GCSL's ``"MultiInputPolicy"``: the softmax or the actor policy, by the env's action space."""

    policies: ClassVar = {spaces.Discrete: GCSLSoftmaxPolicy, spaces.Box: GCSLActorPolicy}
