"""The episode buffer's samplers, by what they serve: the policy's tuples, distance pairs, TD transitions."""
