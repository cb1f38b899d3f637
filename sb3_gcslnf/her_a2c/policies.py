"""HER A2C's policy: softmax logits and V(s, g); samples from the softmax while collecting."""

from sb3_gcslnf.common.value_policies import DiscreteActorValuePolicy


class HerA2CPolicy(DiscreteActorValuePolicy):
    """pi(a | s, g) and V(s, g) with a target copy; a ~ pi(. | s, g) when ``deterministic=False``
    (collection, appendix A), argmax when ``deterministic=True`` (evaluation)."""

    sample_actions = True
