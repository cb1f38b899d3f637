"""Goal-conditioned policies: the base every policy of the package shares, the ``MultiInputPolicy`` selector
and the softmax policy of the imitation baselines."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from sb3_gcslnf.common.hyperparameters import check_hyperparameters
from sb3_gcslnf.common.torch_layers import DEFAULT_NET_ARCH, OptimizerFactory, concat_state_goal, default_optimizer_kwargs, mlp


def check_finite(observation: dict[str, Any]) -> None:
    """Raise a ValueError naming the key whose values are NaN or infinite."""
    for key, value in observation.items():
        if not np.all(np.isfinite(np.asarray(value, dtype=np.float64))):
            raise ValueError(f"observation key {key!r} contains NaN or inf: {value!r}")


def check_observation_shapes(observation: dict[str, Any], space: spaces.Space) -> None:
    """Raise a ValueError naming the key that is missing or has another shape than the observation space's (one
    observation, or a batch of them), or the keys whose batch sizes differ. SB3 checks the first key only."""
    assert isinstance(space, spaces.Dict)
    batch_sizes: dict[str, int | None] = {}
    for key, subspace in space.spaces.items():
        if key not in observation:
            raise ValueError(f"the observation lacks the key {key!r}; it has {', '.join(map(repr, observation))}")
        shape, expected = np.shape(observation[key]), tuple(subspace.shape or ())
        if shape == expected:
            batch_sizes[key] = None
        elif shape[1:] == expected:
            batch_sizes[key] = shape[0]
        else:
            raise ValueError(f"observation key {key!r} has shape {shape}; expected {expected} or (batch, *{expected})")
    if len(set(batch_sizes.values())) > 1:
        sizes = ", ".join(f"{key} {'unbatched' if size is None else size}" for key, size in batch_sizes.items())
        raise ValueError(f"the observation's keys hold different batch sizes: {sizes}")


def check_observation(observation: Any, space: spaces.Space) -> None:
    """Raise a ValueError naming what is wrong with an observation given to ``predict`` for the Dict ``space``: not
    a dict (a flat array), a key missing, one the space lacks, a shape (``check_observation_shapes``), NaN or inf."""
    assert isinstance(space, spaces.Dict)
    keys = ", ".join(map(repr, space.spaces))
    if not isinstance(observation, dict):
        shape = f" of shape {np.shape(observation)}" if isinstance(observation, np.ndarray) else ""
        raise ValueError(f"the observation must be a dict with the keys {keys}, got a {type(observation).__name__}{shape}")
    check_observation_shapes(observation, space)
    extra = [key for key in observation if key not in space.spaces]
    if extra:
        raise ValueError(f"the observation has the key(s) {', '.join(map(repr, extra))} the observation space lacks: {keys}")
    check_finite(observation)


class GoalConditionedPolicy(BasePolicy):
    """Base of every policy in the package: holds the sizes and turns observations into (s, g) inputs.

    :param observation_space: the goal env's Dict space (``observation``, ``achieved_goal``, ``desired_goal``).
    :param action_space: the env's action space.
    :param lr_schedule: learning rate schedule of every optimizer (its value at progress 1 builds them).
    :param net_arch: hidden layer sizes of each network (the paper's [400, 300]).
    :param activation_fn: activation after each hidden layer (SiLU).
    :param optimizer_class: optimizer of every network (Adam).
    :param optimizer_kwargs: its keyword arguments (None: Adam runs fused).
    :param squash_output: whether actions come out of a tanh (set by the Box policies).
    """

    #: attribute names of the optimizers this policy owns (saved and loaded with the model)
    optimizer_names: ClassVar[tuple[str, ...]] = ("optimizer",)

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
        check_hyperparameters(f"{type(self).__name__} policy_kwargs", {"net_arch": net_arch})
        self.net_arch = list(DEFAULT_NET_ARCH if net_arch is None else net_arch)
        self.activation_fn = activation_fn
        self.observation_dim = spaces.flatdim(observation_space["observation"])
        self.goal_dim = spaces.flatdim(observation_space["desired_goal"])

    def _mlp(self, input_dim: int, output_dim: int, squash: bool = False) -> nn.Sequential:
        return mlp(input_dim, output_dim, self.net_arch, self.activation_fn, squash=squash)

    def _make_optimizer(self, module: nn.Module, lr_schedule: Schedule) -> th.optim.Optimizer:
        optimizer_class = cast(OptimizerFactory, self.optimizer_class)  # Optimizer's own __init__ takes no lr
        return optimizer_class(module.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)

    @property
    def optimizers(self) -> list[th.optim.Optimizer]:
        return [getattr(self, name) for name in self.optimizer_names]

    @staticmethod
    def state_goal(observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """The networks' input: concat(s, g), each flattened per row."""
        return concat_state_goal(observation, goal)

    def _state_desired_goal(self, observation: PyTorchObs) -> th.Tensor:
        assert isinstance(observation, dict)
        return self.state_goal(observation["observation"], observation["desired_goal"])

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = False):
        check_observation(observation, self.observation_space)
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


class ActionSpaceSelector(BasePolicy):
    """``MultiInputPolicy`` of an algorithm: building it builds the policy class of the env's action space.

    Subclasses set ``policies`` (action space type -> policy class); an algorithm lists its subclass in
    ``policy_aliases["MultiInputPolicy"]``, so the string works as in SB3 and ``load`` picks the same class.
    """

    policies: ClassVar[dict[type[spaces.Space], type[GoalConditionedPolicy]]] = {}

    def __new__(cls, observation_space: spaces.Dict, action_space: spaces.Space, *args, **kwargs):
        return cls.policy_class_for(action_space)(observation_space, action_space, *args, **kwargs)

    @classmethod
    def policy_class_for(cls, action_space: spaces.Space) -> type[GoalConditionedPolicy]:
        for space_type, policy_class in cls.policies.items():
            if isinstance(action_space, space_type):
                return policy_class
        raise ValueError(f"{cls.__qualname__} has no policy for {action_space}")


class SoftmaxGoalPolicy(GoalConditionedPolicy):
    """pi(a | s, g) = softmax(logits), the logits an MLP on concat(s, g) (``logits_net``); acts greedily (argmax)."""

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Discrete, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        self.logits_net = self._mlp(self.observation_dim + self.goal_dim, int(action_space.n))
        self.optimizer = self._make_optimizer(self.logits_net, lr_schedule)

    def action_logits(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """Softmax logits of every action, shape (batch, n_actions)."""
        return self.logits_net(self.state_goal(observation, goal))

    def action_scores(self, observation: PyTorchObs) -> th.Tensor:
        """Per-action scores for the desired goal (the logits); the greedy action is their argmax."""
        assert isinstance(observation, dict)
        return self.action_logits(observation["observation"], observation["desired_goal"])

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self.action_scores(observation).argmax(dim=1)
