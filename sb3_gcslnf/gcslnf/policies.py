"""GCSL-NF's networks: logistic Q heads for Discrete actions, a logistic critic and a deterministic actor for Box."""

from __future__ import annotations

import copy
from typing import Any, ClassVar, NamedTuple

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from stable_baselines3.common.utils import polyak_update
from torch import nn

from sb3_gcslnf.common.episode_buffer import HindsightSamples, OriginalGoalSamples
from sb3_gcslnf.common.normalization import RunningNormalizer
from sb3_gcslnf.common.policies import ActionSpaceSelector, GoalConditionedPolicy
from sb3_gcslnf.gcslnf.losses import action_penalty, actor_loss, imitation_penalty, pre_activation_penalty

SATURATED = 0.99  # an action component beyond this magnitude counts as at the actor's bound


class FeedbackLogits(NamedTuple):
    """What eq. 2 / 10 and eq. 4 need from Q: logits of the taken and the negative actions of the hindsight
    rows, shapes (B_h,) and (B_h, K), and of the taken actions of the original-goal rows, shape (B_o,)."""

    hindsight_taken: th.Tensor
    hindsight_negatives: th.Tensor
    original_taken: th.Tensor


def _rows(hindsight: HindsightSamples, original: OriginalGoalSamples) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
    """Observations, goals and actions of the hindsight rows followed by the original-goal rows."""
    return (
        th.cat([hindsight.observations, original.observations]),
        th.cat([hindsight.goals, original.desired_goals]),
        th.cat([hindsight.actions, original.actions]),
    )


class GCSLNFPolicy(GoalConditionedPolicy):
    """Q_theta of GCSL-NF (``q_net``, trained by eq. 5 with ``q_optimizer``); Box policies add an actor.

    :param normalize_inputs: normalise observations and goals with their running mean and std, clipped, before
        every network of the policy (``RunningNormalizer``; not in the paper). False: the raw inputs; ``GCSLNF``
        sets it to True where the observation or goal space is unbounded.
    """

    optimizer_names: ClassVar[tuple[str, ...]] = ("q_optimizer",)
    q_optimizer: th.optim.Optimizer

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        lr_schedule: Schedule,
        normalize_inputs: bool = False,
        **kwargs: Any,
    ):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        if not isinstance(normalize_inputs, bool):
            raise ValueError(f"normalize_inputs must be True or False, got {normalize_inputs!r}")
        self.normalize_inputs = normalize_inputs
        if normalize_inputs:
            self.observation_normalizer = RunningNormalizer(self.observation_dim)
            self.goal_normalizer = RunningNormalizer(self.goal_dim)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "normalize_inputs": self.normalize_inputs}

    def state_goal(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:  # type: ignore[override]
        """concat(s, g), each normalised when ``normalize_inputs``."""
        if self.normalize_inputs:
            observation, goal = self.observation_normalizer(observation), self.goal_normalizer(goal)
        return th.cat([observation.flatten(1).float(), goal.flatten(1).float()], dim=1)

    def update_normalizers(self, hindsight: HindsightSamples, original: OriginalGoalSamples) -> None:
        """Add a training batch's observations and goals to the running statistics (with ``normalize_inputs``)."""
        if self.normalize_inputs:
            observations, goals, _ = _rows(hindsight, original)
            self.observation_normalizer.update(observations)
            self.goal_normalizer.update(goals)

    def feedback_logits(self, hindsight: HindsightSamples, original: OriginalGoalSamples) -> FeedbackLogits:
        """Q's logits for L+ and L_o, from one forward pass over both kinds of rows."""
        raise NotImplementedError

    def actor_step(self, hindsight: HindsightSamples, original: OriginalGoalSamples, tau: float = 1.0) -> dict[str, float]:
        """After Q's update: one update of the actor and a Polyak step of rate ``tau`` of its target, if the policy
        has an actor (Box); returns the values to log."""
        return {}


class DiscreteGCSLNFPolicy(GCSLNFPolicy):
    """One logistic output per action, Q(a | s, g) = sigmoid(logit_a); acts greedily (argmax).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``normalize_inputs``, ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    def __init__(self, observation_space: spaces.Dict, action_space: spaces.Discrete, lr_schedule: Schedule, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        self.q_net = self._mlp(self.observation_dim + self.goal_dim, int(action_space.n))
        self.q_optimizer = self._make_optimizer(self.q_net, lr_schedule)

    def action_logits(self, observation: th.Tensor, goal: th.Tensor) -> th.Tensor:
        """Logits of Q(a | s, g) for every action, shape (batch, n_actions)."""
        return self.q_net(self.state_goal(observation, goal))

    def action_scores(self, observation: PyTorchObs) -> th.Tensor:
        """Per-action logits for the desired goal; the greedy action is their argmax."""
        assert isinstance(observation, dict)
        return self.action_logits(observation["observation"], observation["desired_goal"])

    def feedback_logits(self, hindsight: HindsightSamples, original: OriginalGoalSamples) -> FeedbackLogits:
        observations, goals, actions = _rows(hindsight, original)
        logits = self.action_logits(observations, goals)
        taken = logits.gather(1, actions.long().view(-1, 1)).squeeze(1)
        hindsight_taken, original_taken = taken.split([len(hindsight.observations), len(original.observations)])
        return FeedbackLogits(hindsight_taken, logits[: len(hindsight.observations)], original_taken)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self.action_scores(observation).argmax(dim=1)


class ContinuousGCSLNFPolicy(GCSLNFPolicy):
    """Logistic critic Q(a, s, g) (``q_net``) and deterministic actor pi(s, g) in [-1, 1] (``actor``: an MLP
    whose last module bounds its pre-activation, tanh or a clip), section 5.4.1.

    Eq. 10's negative is the action of ``actor_target``, a Polyak average of the actor (with the algorithm's
    ``tau = 1``, the default, it is the actor itself, as in the paper).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param random_negatives: uniform random actions per hindsight row added to eq. 10's negatives beside the
        actor's (0: the actor's action is the only negative, as in the paper).
    :param action_l2: weight of a penalty on the actor's squared action added to eq. 11, as the original HER's
        ``action_l2`` (0: eq. 11 alone, as in the paper); it keeps the tanh off its bounds.
    :param pre_tanh_l2: weight of a penalty on the actor's squared pre-activation added to eq. 11 (0: none, as in
        the paper); it pulls a saturated tanh back where its gradient is not zero.
    :param imitation_l2: weight of a behaviour-cloning term on the hindsight rows added to eq. 11, weight *
        E[||pi(s_t, g') - a_t||^2 / action_dim] (0: eq. 11 alone, as in the paper); it holds the actor near the
        actions that reached g', where the critic has data, rather than where the critic extrapolates (the bounds).
    :param actor_bound: how the actor's output is kept in [-1, 1]: ``"tanh"`` (the paper's reading of a
        deterministic actor, as DDPG's) or ``"clip"`` (clipped, the identity inside the bounds).
    :param kwargs: ``normalize_inputs``, ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    optimizer_names: ClassVar[tuple[str, ...]] = ("q_optimizer", "actor_optimizer")
    ACTOR_BOUNDS = ("tanh", "clip")

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        random_negatives: int = 0,
        action_l2: float = 0.0,
        pre_tanh_l2: float = 0.0,
        actor_bound: str = "tanh",
        imitation_l2: float = 0.0,
        **kwargs,
    ):
        super().__init__(observation_space, action_space, lr_schedule, squash_output=True, **kwargs)
        if not (isinstance(random_negatives, int) and random_negatives >= 0):
            raise ValueError(f"random_negatives must be an int >= 0, got {random_negatives!r}")
        for name, weight in (("action_l2", action_l2), ("pre_tanh_l2", pre_tanh_l2), ("imitation_l2", imitation_l2)):
            if not (isinstance(weight, (int, float)) and weight >= 0):
                raise ValueError(f"{name} must be a number >= 0, got {weight!r}")
        if actor_bound not in self.ACTOR_BOUNDS:
            raise ValueError(f"actor_bound must be one of {self.ACTOR_BOUNDS}, got {actor_bound!r}")
        self.random_negatives, self.action_l2, self.pre_tanh_l2 = random_negatives, float(action_l2), float(pre_tanh_l2)
        self.imitation_l2 = float(imitation_l2)
        self.actor_bound = actor_bound
        action_dim = spaces.flatdim(action_space)
        inputs = self.observation_dim + self.goal_dim
        bounded = self._mlp(inputs, action_dim, squash=actor_bound == "tanh")
        self.actor = bounded if actor_bound == "tanh" else nn.Sequential(*bounded, nn.Hardtanh())
        self.q_net = self._mlp(inputs + action_dim, 1)
        self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)  # a copy: draws no random numbers
        self.q_optimizer = self._make_optimizer(self.q_net, lr_schedule)
        self.actor_optimizer = self._make_optimizer(self.actor, lr_schedule)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        options = {"random_negatives": self.random_negatives, "action_l2": self.action_l2,
                   "pre_tanh_l2": self.pre_tanh_l2, "actor_bound": self.actor_bound,
                   "imitation_l2": self.imitation_l2}  # fmt: skip
        return {**super()._get_constructor_parameters(), **options}

    def q_logits(self, state_goal: th.Tensor, action: th.Tensor) -> th.Tensor:
        """Logit of Q(a, s, g) from concat(s, g) and a, shape (batch,)."""
        return self.q_net(th.cat([state_goal, action.flatten(1).float()], dim=1)).squeeze(1)

    def feedback_logits(self, hindsight: HindsightSamples, original: OriginalGoalSamples) -> FeedbackLogits:
        observations, goals, actions = _rows(hindsight, original)
        state_goal = self.state_goal(observations, goals)
        n_hindsight, n_original = len(hindsight.observations), len(original.observations)
        negatives = 1 + self.random_negatives
        with th.no_grad():  # eq. 10's negatives, no gradient to the actor: (n_hindsight, negatives, action_dim)
            negative_actions = self.actor_target(state_goal[:n_hindsight])[:, None].repeat(1, negatives, 1)
            if self.random_negatives:
                negative_actions[:, 1:].uniform_(-1.0, 1.0)
        negative_rows = state_goal[:n_hindsight].repeat_interleave(negatives, dim=0)
        logits = self.q_logits(th.cat([state_goal, negative_rows]), th.cat([actions, negative_actions.flatten(0, 1)]))
        hindsight_taken, original_taken, negative = logits.split([n_hindsight, n_original, n_hindsight * negatives])
        return FeedbackLogits(hindsight_taken, negative.view(n_hindsight, negatives), original_taken)

    def actor_step(self, hindsight: HindsightSamples, original: OriginalGoalSamples, tau: float = 1.0) -> dict[str, float]:
        """Eq. 11 (with the penalties that are on); logs the loss and the saturation instruments: the share of action
        components at the bounds (|a| > 0.99) and the mean |pre-activation|."""
        observations, goals, _ = _rows(hindsight, original)
        state_goal = self.state_goal(observations, goals)
        pre_activation = self.actor[:-1](state_goal)
        actions = self.actor[-1](pre_activation)
        loss = actor_loss(self.q_logits(state_goal, actions)) + action_penalty(actions, self.action_l2)
        if self.pre_tanh_l2:
            loss = loss + pre_activation_penalty(pre_activation, self.pre_tanh_l2)
        if self.imitation_l2:
            n_hindsight = len(hindsight.observations)
            loss = loss + imitation_penalty(actions[:n_hindsight], hindsight.actions, self.imitation_l2)
        self.actor_optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.actor_optimizer.step()
        polyak_update(self.actor.parameters(), self.actor_target.parameters(), tau)
        saturated = (actions.detach().abs() > SATURATED).float().mean()
        return {"actor_loss": loss.item(), "actor_saturation": saturated.item(),
                "actor_pre_activation": pre_activation.detach().abs().mean().item()}  # fmt: skip

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self.actor(self._state_desired_goal(observation))


class MultiInputPolicy(ActionSpaceSelector):
    """GCSL-NF's ``"MultiInputPolicy"``: the Discrete or the Box policy, by the env's action space."""

    policies: ClassVar = {spaces.Discrete: DiscreteGCSLNFPolicy, spaces.Box: ContinuousGCSLNFPolicy}
