"""Goal-conditioned policies: networks on concat(observation, goal) built from Dict observations."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.common.type_aliases import Schedule
from torch import nn

DEFAULT_NET_ARCH = [400, 300]  # paper appendix B


def mlp(input_dim: int, output_dim: int, net_arch: list[int], activation_fn: type[nn.Module], squash: bool = False) -> nn.Sequential:
    """Fully connected network, ``net_arch`` hidden layers (the paper's [400, 300] SiLU by default)."""
    return nn.Sequential(*create_mlp(input_dim, output_dim, net_arch, activation_fn, squash_output=squash))


def default_optimizer_kwargs(optimizer_class: type[th.optim.Optimizer], kwargs: dict[str, Any] | None) -> dict[str, Any]:
    """Adam runs fused (the same update in one kernel, about 0.3 ms less per step on a CPU) unless told otherwise."""
    if kwargs is None and optimizer_class is th.optim.Adam:
        return {"fused": True}
    return dict(kwargs or {})


def check_finite(observation: dict[str, Any]) -> None:
    """Raise a ValueError naming the key whose values are NaN or infinite."""
    for key, value in observation.items():
        if not np.all(np.isfinite(np.asarray(value, dtype=np.float64))):
            raise ValueError(f"observation key {key!r} contains NaN or inf: {value!r}")


class GoalConditionedPolicy(BasePolicy):
    """Base of every policy in the package: holds the sizes and turns observations into (s, g) inputs.

    :param net_arch: hidden layer sizes of each network.
    :param activation_fn: activation after each hidden layer.
    """

    #: attribute names of the optimizers this policy owns (saved and loaded with the model)
    optimizer_names: tuple[str, ...] = ("optimizer",)

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.SiLU,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        squash_output: bool = False,
    ):
        super().__init__(
            observation_space,
            action_space,
            optimizer_class=optimizer_class,
            optimizer_kwargs=default_optimizer_kwargs(optimizer_class, optimizer_kwargs),
            squash_output=squash_output,
            normalize_images=False,
        )
        self.net_arch = list(DEFAULT_NET_ARCH if net_arch is None else net_arch)
        self.activation_fn = activation_fn
        self.observation_dim = spaces.flatdim(observation_space["observation"])
        self.goal_dim = spaces.flatdim(observation_space["desired_goal"])

    def _make_optimizer(self, module: nn.Module, lr_schedule: Schedule) -> th.optim.Optimizer:
        return self.optimizer_class(module.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)

    @staticmethod
    def state_goal(observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """The networks' input: concat(s, g), each flattened per row."""
        return th.cat([observation.flatten(1).float(), goal.flatten(1).float()], dim=1)

    def _state_desired_goal(self, observation: dict[str, th.Tensor]) -> th.Tensor:
        return self.state_goal(observation["observation"], observation["desired_goal"])

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = False):
        if isinstance(observation, dict):
            check_finite(observation)
        return super().predict(observation, state, episode_start, deterministic)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.pop("normalize_images")  # goals are never images
        data.update(
            net_arch=self.net_arch,
            activation_fn=self.activation_fn,
            optimizer_class=self.optimizer_class,
            optimizer_kwargs=self.optimizer_kwargs,
            lr_schedule=self._dummy_schedule,
        )
        return data


class DiscreteGoalPolicy(GoalConditionedPolicy):
    """One logistic output per action, Q(a | s, g) = sigmoid(logit_a); acts greedily (argmax)."""

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Discrete, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        self.q_net = mlp(self.observation_dim + self.goal_dim, int(action_space.n), self.net_arch, self.activation_fn)
        self.optimizer = self._make_optimizer(self.q_net, lr_schedule)

    def action_logits(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """Logits of all actions, shape (batch, n_actions)."""
        return self.q_net(self.state_goal(observation, goal))

    def action_scores(self, observation: dict[str, th.Tensor]) -> th.Tensor:
        """Per-action scores for the desired goal; the greedy action is their argmax."""
        return self.action_logits(observation["observation"], observation["desired_goal"])

    def _predict(self, observation: dict[str, th.Tensor], deterministic: bool = True) -> th.Tensor:
        return self.action_scores(observation).argmax(dim=1)


class ContinuousGoalPolicy(GoalConditionedPolicy):
    """Deterministic actor pi(s, g) in [-1, 1] (tanh) and logistic critic Q(a, s, g) (paper section 5.4.1)."""

    optimizer_names = ("actor_optimizer", "critic_optimizer")

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Box, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, squash_output=True, **kwargs)
        action_dim = spaces.flatdim(action_space)
        inputs = self.observation_dim + self.goal_dim
        self.actor = mlp(inputs, action_dim, self.net_arch, self.activation_fn, squash=True)
        self.critic = mlp(inputs + action_dim, 1, self.net_arch, self.activation_fn)
        self.actor_optimizer = self._make_optimizer(self.actor, lr_schedule)
        self.critic_optimizer = self._make_optimizer(self.critic, lr_schedule)

    def critic_logits(self, state_goal: th.Tensor, action: th.Tensor) -> th.Tensor:
        """Logit of Q(a, s, g), shape (batch,)."""
        return self.critic(th.cat([state_goal, action.flatten(1).float()], dim=1)).squeeze(1)

    def _predict(self, observation: dict[str, th.Tensor], deterministic: bool = True) -> th.Tensor:
        return self.actor(self._state_desired_goal(observation))
