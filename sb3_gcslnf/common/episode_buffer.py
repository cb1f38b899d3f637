"""A replay buffer that knows whole episodes, with the paper's samplers: ``EpisodeReplayBuffer`` joins the storage
and episode bookkeeping (``episode_storage``) with the samplers (``samplers``), each in a module of its own."""

from __future__ import annotations

from sb3_gcslnf.common.episode_storage import BEHAVIOUR_LOG_PROB, GOAL_KEYS, EpisodeStorage
from sb3_gcslnf.common.samplers.distance_pairs import DistancePairSampler
from sb3_gcslnf.common.samplers.hindsight import HindsightSampler, check_future_discount
from sb3_gcslnf.common.samplers.transitions import TransitionSampler
from sb3_gcslnf.common.samples import (
    DistancePairs,
    EpisodeIndex,
    GoalTransitions,
    HindsightSamples,
    OriginalGoalSamples,
    RewardFunction,
    StateTransitions,
)

__all__ = [
    "BEHAVIOUR_LOG_PROB",
    "GOAL_KEYS",
    "DistancePairs",
    "EpisodeIndex",
    "EpisodeReplayBuffer",
    "EpisodeStorage",
    "GoalTransitions",
    "HindsightSamples",
    "OriginalGoalSamples",
    "RewardFunction",
    "StateTransitions",
    "check_future_discount",
]


class EpisodeReplayBuffer(HindsightSampler, DistancePairSampler, TransitionSampler):
    """Dict replay buffer with episode bookkeeping per env column and vectorised samplers.

    Only finished episodes are sampled. Each sampler takes the env: given a ``VecNormalize``, it returns
    observations normalised as the policy sees them (the stored ones stay raw, as in SB3's buffers), and
    every goal (desired, relabelled achieved, final achieved) normalised with the ``desired_goal`` statistics,
    the scale of the policy's goal input; rewards are computed on raw goals, then normalised.

    :param buffer_size: total number of transitions kept (over all env columns), FIFO.
    :param observation_space: the goal env's Dict observation space.
    :param action_space: its action space.
    :param device: where the sampled tensors go.
    :param n_envs: number of env columns.
    :param optimize_memory_usage: not supported (next observations are stored explicitly).
    :param handle_timeout_termination: keep time-limit truncations apart from terminations (True).
    """
