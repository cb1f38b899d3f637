"""Contrastive GCRL's networks: the critic f(s, a, g) = phi(s, a)^T psi(g) and, for Box actions, an actor."""

from __future__ import annotations

from typing import ClassVar

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from sb3_gcslnf.common.episode_buffer import HindsightSamples
from sb3_gcslnf.common.policies import ActionSpaceSelector, GoalConditionedPolicy
from sb3_gcslnf.common.torch_layers import minimise, mlp
from sb3_gcslnf.crl.losses import actor_loss


class ContrastiveCritic(nn.Module):
    """phi: (state[, action]) -> ``n_heads`` representations of size ``representation_dim``; psi: goal -> one.

    Discrete actions use one head per action (phi(s, a) for every a in one pass); Box actions one head on
    concat(s, a)."""

    def __init__(
        self,
        state_action_dim: int,
        goal_dim: int,
        representation_dim: int,
        n_heads: int,
        net_arch: list[int],
        activation_fn: type[nn.Module],
    ):
        super().__init__()
        self.representation_dim = representation_dim
        self.state_action_encoder = mlp(state_action_dim, n_heads * representation_dim, net_arch, activation_fn)
        self.goal_encoder = mlp(goal_dim, representation_dim, net_arch, activation_fn)

    def state_action(self, inputs: th.Tensor) -> th.Tensor:
        """phi, shape (batch, n_heads, representation_dim)."""
        return self.state_action_encoder(inputs).view(len(inputs), -1, self.representation_dim)

    def goal(self, goal: th.Tensor) -> th.Tensor:
        """psi, shape (batch, representation_dim)."""
        return self.goal_encoder(goal.flatten(1).float())


class ContrastivePolicy(GoalConditionedPolicy):
    """Base of both variants: ``critic_logits`` gives the (B, B) matrix f(s_i, a_i, g_j) of eq. 20, trained with
    ``critic_optimizer``; the Box variant adds an actor.

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param representation_dim: size of phi(s, a) and psi(g) (64).
    :param n_heads: phi's outputs per input row (set by the subclass: one per action, or one).
    :param state_action_dim: size of phi's input (set by the subclass; default: the observation's).
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    optimizer_names: ClassVar[tuple[str, ...]] = ("critic_optimizer",)

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        lr_schedule: Schedule,
        representation_dim: int = 64,
        n_heads: int = 1,
        state_action_dim: int | None = None,
        **kwargs,
    ):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        self.representation_dim = representation_dim
        self.critic = ContrastiveCritic(
            state_action_dim or self.observation_dim,
            self.goal_dim,
            representation_dim,
            n_heads,
            self.net_arch,
            self.activation_fn,
        )
        self.critic_optimizer = self._make_optimizer(self.critic, lr_schedule)

    def state_action_representation(self, observation: th.Tensor, action: th.Tensor) -> th.Tensor:
        """phi(s, a), shape (batch, representation_dim)."""
        raise NotImplementedError

    def critic_logits(self, observation: th.Tensor, action: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """f(s_i, a_i, g_j) for every pair of rows i, j, shape (B, B)."""
        return self.state_action_representation(observation, action) @ self.critic.goal(goal).T

    def actor_step(self, hindsight: HindsightSamples) -> dict[str, float]:
        """After the critic's update: one update of the actor, if the policy has one (Box); returns the values to log."""
        return {}

    def _get_constructor_parameters(self):
        return {**super()._get_constructor_parameters(), "representation_dim": self.representation_dim}


class DiscreteContrastivePolicy(ContrastivePolicy):
    """phi(s) has one head per action; acts greedily, argmax_a f(s, a, g) (eq. 21).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param sampling_temperature: None: greedy also when collecting (the paper's reading). A temperature T > 0:
        ``predict(deterministic=False)``, which collection calls, samples a ~ softmax(f(s, ., g) / T); since
        f = log p(g | s, a) / p(g) at the optimum, T = 1 picks each action in proportion to the probability that it leads to g.
        Evaluation (``deterministic=True``) stays greedy.
    :param kwargs: ``representation_dim`` and those of ``GoalConditionedPolicy``.
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Discrete,
        lr_schedule: Schedule,
        sampling_temperature: float | None = None,
        **kwargs,
    ):
        if sampling_temperature is not None and not sampling_temperature > 0:
            raise ValueError(f"sampling_temperature must be None or > 0, got {sampling_temperature!r}")
        super().__init__(observation_space, action_space, lr_schedule, n_heads=int(action_space.n), **kwargs)
        self.sampling_temperature = sampling_temperature

    def state_action_representation(self, observation: th.Tensor, action: th.Tensor) -> th.Tensor:
        heads = self.critic.state_action(observation.flatten(1).float())
        return heads[th.arange(len(heads), device=heads.device), action.long().view(-1)]

    def action_scores(self, observation: PyTorchObs) -> th.Tensor:
        """f(s, a, g) of every action for the desired goal, shape (batch, n_actions)."""
        assert isinstance(observation, dict)
        heads = self.critic.state_action(observation["observation"].flatten(1).float())
        return th.einsum("bad,bd->ba", heads, self.critic.goal(observation["desired_goal"]))

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        scores = self.action_scores(observation)
        if deterministic or self.sampling_temperature is None:
            return scores.argmax(dim=1)
        return th.distributions.Categorical(logits=scores / self.sampling_temperature).sample()

    def _get_constructor_parameters(self):
        return {**super()._get_constructor_parameters(), "sampling_temperature": self.sampling_temperature}


class ContinuousContrastivePolicy(ContrastivePolicy):
    """phi on concat(s, a) and a deterministic actor pi(s, g) in [-1, 1] (tanh) that maximises f (eq. 21).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``representation_dim`` and those of ``GoalConditionedPolicy``.
    """

    optimizer_names: ClassVar[tuple[str, ...]] = ("critic_optimizer", "actor_optimizer")

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Box, lr_schedule: Schedule, **kwargs):
        action_dim = spaces.flatdim(action_space)
        state_action_dim = spaces.flatdim(observation_space["observation"]) + action_dim
        kwargs.update(squash_output=True, state_action_dim=state_action_dim)
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        state_goal_dim = self.observation_dim + self.goal_dim
        self.actor = self._mlp(state_goal_dim, action_dim, squash=True)
        self.actor_optimizer = self._make_optimizer(self.actor, lr_schedule)

    def state_action_representation(self, observation: th.Tensor, action: th.Tensor) -> th.Tensor:
        inputs = th.cat([observation.flatten(1).float(), action.flatten(1).float()], dim=1)
        return self.critic.state_action(inputs)[:, 0]

    def policy_action_logits(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """f(s, pi(s, g), g) per row; gradients reach the actor (and the critic, whose optimizer is not stepped)."""
        action = self.actor(self.state_goal(observation, goal))
        return (self.state_action_representation(observation, action) * self.critic.goal(goal)).sum(dim=1)

    def actor_step(self, hindsight: HindsightSamples) -> dict[str, float]:
        """Eq. 21 on the same rows (states and hindsight goals, as in the CRL original); the critic is not stepped."""
        loss = actor_loss(self.policy_action_logits(hindsight.observations, hindsight.goals))
        minimise(loss, [self.actor_optimizer])
        return {"actor_loss": loss.item()}

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self.actor(self._state_desired_goal(observation))


class MultiInputPolicy(ActionSpaceSelector):
    """Contrastive GCRL's ``"MultiInputPolicy"``: the Discrete or the Box policy, by the env's action space."""

    policies: ClassVar = {spaces.Discrete: DiscreteContrastivePolicy, spaces.Box: ContinuousContrastivePolicy}
