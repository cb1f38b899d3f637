"""The initial-bias protocol of paper section 5.1.2.

Before training, the policy takes ``gradient_steps`` (10) gradient steps that push up
the score of one action ("right" in the paper: the env registry's ``initial_bias_action``,
``PointMass``'s ``RIGHT``) on random states and goals, so that
the fresh agent starts out preferring it. The same function serves every discrete
algorithm of the package (their policies expose ``action_scores``) and SB3's DQN
(its ``q_net``), so that all algorithms of the experiment start from the same kind of bias.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

import numpy as np
import torch as th
import torch.nn.functional as F
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm

_ScoreFunction = Callable[[dict[str, th.Tensor]], th.Tensor]


def _action_scores(model: BaseAlgorithm, observation: dict[str, th.Tensor]) -> th.Tensor:
    policy = model.policy
    if hasattr(policy, "action_scores"):
        return cast(_ScoreFunction, policy.action_scores)(observation)
    if hasattr(policy, "q_net"):  # SB3 DQN
        return cast(_ScoreFunction, policy.q_net)(observation)
    raise TypeError(f"{type(model).__name__}'s policy exposes neither action_scores nor q_net")


def apply_initial_bias(
    model: BaseAlgorithm,
    action: int,
    gradient_steps: int = 10,
    batch_size: int = 256,
    learning_rate: float = 1e-3,
) -> None:
    """Take ``gradient_steps`` Adam steps of cross entropy towards ``action`` on states and goals drawn
    uniformly from the observation space. A separate optimizer is used, so every algorithm gets the same
    update and its own optimizer state stays fresh.

    :param model: a fresh model with Discrete actions (any of this package's, or SB3's DQN).
    :param action: the action to favour (the paper's "right": ``sb3_gcslnf.envs.point_mass.RIGHT``).
    :param gradient_steps: number of steps (10).
    :param batch_size: random (state, goal) rows per step.
    :param learning_rate: Adam learning rate of the bias steps.
    """
    if not isinstance(model.action_space, spaces.Discrete):
        raise ValueError(f"the initial bias applies to Discrete action spaces, got {model.action_space}")
    if not 0 <= action < model.action_space.n:
        raise ValueError(f"action must be in [0, {model.action_space.n}), got {action}")
    space = cast(spaces.Dict, model.observation_space)
    target = th.full((batch_size,), action, dtype=th.long, device=model.device)
    optimizer = th.optim.Adam(model.policy.parameters(), lr=learning_rate)
    model.policy.set_training_mode(True)
    for _ in range(gradient_steps):
        batch = {key: np.stack([space[key].sample() for _ in range(batch_size)]) for key in space.spaces}
        observation, _ = model.policy.obs_to_tensor(batch)
        loss = F.cross_entropy(_action_scores(model, cast(dict[str, th.Tensor], observation)), target)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    if hasattr(model.policy, "q_net_target"):  # SB3 DQN: its TD targets start from the same biased network
        cast(th.nn.Module, model.policy.q_net_target).load_state_dict(cast(th.nn.Module, model.policy.q_net).state_dict())
    model.policy.set_training_mode(False)
