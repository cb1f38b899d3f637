"""HER A2C's policy: softmax logits and V(s, g); samples from the softmax while collecting."""

from typing import ClassVar

from gymnasium import spaces

from sb3_gcslnf.common.policies import ActionSpaceSelector
from sb3_gcslnf.common.value_policies import ActorValuePolicy


class HerA2CPolicy(ActorValuePolicy):
    """pi(a | s, g) and V(s, g) with a target copy; a ~ pi(. | s, g) when ``deterministic=False``
    (collection, appendix A), argmax when ``deterministic=True`` (evaluation).

    :param observation_space, action_space, lr_schedule: as in ``GoalConditionedPolicy``.
    :param kwargs: ``net_arch``, ``activation_fn``, ``optimizer_class``, ``optimizer_kwargs``.
    """

    sample_actions = True


class MultiInputPolicy(ActionSpaceSelector):
    """HER A2C's ``"MultiInputPolicy"`` (Discrete actions only)."""

    policies: ClassVar = {spaces.Discrete: HerA2CPolicy}
