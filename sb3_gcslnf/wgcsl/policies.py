"""W-GCSL's policy: softmax logits and V(s, g), acting greedily (argmax) after the random episodes."""

from typing import ClassVar

from gymnasium import spaces

from sb3_gcslnf.common.policies import ActionSpaceSelector
from sb3_gcslnf.common.value_policies import ActorValuePolicy


class WGCSLPolicy(ActorValuePolicy):
    """pi(a | s, g) and V(s, g) with a target copy; always acts by argmax_a pi(a | s, g) (appendix A).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    sample_actions = False


class MultiInputPolicy(ActionSpaceSelector):
    """W-GCSL's ``"MultiInputPolicy"`` (Discrete actions only)."""

    policies: ClassVar = {spaces.Discrete: WGCSLPolicy}
