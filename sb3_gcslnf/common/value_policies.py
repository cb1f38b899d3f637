"""A discrete softmax policy with a goal-conditioned state value V(s, g) and its target copy."""

from __future__ import annotations

import copy
from typing import ClassVar

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule

from sb3_gcslnf.common.policies import SoftmaxGoalPolicy


def taken_log_probabilities(log_pi: th.Tensor, actions: th.Tensor) -> th.Tensor:
    """log pi(a_t | s, g) from the (batch, n_actions) log-policy and the taken actions, shape (batch,)."""
    return log_pi.gather(1, actions.long().view(-1, 1)).squeeze(1)


class ActorValuePolicy(SoftmaxGoalPolicy):
    """pi(a | s, g) = softmax(logits) (``logits_net``, ``optimizer``) and V(s, g) (``value_net``,
    ``value_optimizer``), each an MLP on concat(s, g); ``value_target`` is the target network of the TD targets.

    Subclasses set ``sample_actions``: True samples a ~ pi when ``deterministic=False`` (as during
    collection); otherwise, and always when ``deterministic=True``, the action is argmax_a pi(a | s, g).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    optimizer_names: ClassVar[tuple[str, ...]] = ("optimizer", "value_optimizer")
    sample_actions: ClassVar[bool] = False

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Discrete, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        self.value_net = self._mlp(self.observation_dim + self.goal_dim, 1)
        self.value_target = copy.deepcopy(self.value_net).requires_grad_(False)
        self.value_optimizer = self._make_optimizer(self.value_net, lr_schedule)

    def value(self, observation: th.Tensor, goal: th.Tensor, target: bool = False) -> th.Tensor:
        """V(s, g), shape (batch,); ``target=True`` evaluates the target network."""
        network = self.value_target if target else self.value_net
        return network(self.state_goal(observation, goal)).squeeze(1)

    def log_policy(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """log pi(. | s, g) of every action, shape (batch, n_actions)."""
        return th.log_softmax(self.action_logits(observation, goal), dim=1)

    def set_training_mode(self, mode: bool) -> None:
        super().set_training_mode(mode)
        self.value_target.train(False)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        scores = self.action_scores(observation)
        if self.sample_actions and not deterministic:
            return th.distributions.Categorical(logits=scores).sample()
        return scores.argmax(dim=1)
