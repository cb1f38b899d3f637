"""What every algorithm of the package shares: the base classes, the episode buffer and its samplers, the
policies' building blocks, the checks of goal envs and of constructor arguments, and the paper's protocols
(evaluation by final distance, the initial bias, the random warm-up)."""
