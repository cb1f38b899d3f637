"""W-GCSL's policy: softmax logits and V(s, g), acting greedily (argmax) after the random episodes."""

from sb3_gcslnf.common.value_policies import DiscreteActorValuePolicy


class WGCSLPolicy(DiscreteActorValuePolicy):
    """pi(a | s, g) and V(s, g) with a target copy; always acts by argmax_a pi(a | s, g) (appendix A)."""

    sample_actions = False
