"""Shared by the baselines: a ``train()`` made of independent gradient steps, and the random warm-up."""

from __future__ import annotations

from collections import defaultdict

import torch as th
from stable_baselines3.common.vec_env import VecEnv

from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm


def random_warmup_steps(env: VecEnv | None, random_episodes: int, episode_length: int | None) -> int:
    """SB3's ``learning_starts`` for ``random_episodes`` trajectories of random actions (over all env columns):
    ``random_episodes * T``, with T = ``episode_length`` or the env's ``spec.max_episode_steps``.
    Without env and T (as in ``load``, which then restores the saved ``learning_starts``) it returns 0."""
    if random_episodes < 0:
        raise ValueError(f"random_episodes must be >= 0, got {random_episodes}")
    if random_episodes == 0 or (env is None and episode_length is None):
        return 0
    if episode_length is None:
        spec = env.get_attr("spec", indices=[0])[0]
        episode_length = getattr(spec, "max_episode_steps", None)
    if episode_length is None:
        raise ValueError(
            "random_episodes > 0 needs the episode length: pass episode_length or an env with a TimeLimit spec"
        )
    return random_episodes * episode_length


class SteppedGoalAlgorithm(GoalConditionedAlgorithm):
    """``train`` runs ``gradient_steps`` calls of ``_gradient_step(batch_size)`` and logs the mean of each value
    it returns under ``train/<key>``. Subclasses implement ``_gradient_step``."""

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if not self._ready_to_train():
            return
        self.policy.set_training_mode(True)
        self._update_learning_rate(self._optimizers())
        logs: dict[str, list[float]] = defaultdict(list)
        for _ in range(gradient_steps):
            for key, value in self._gradient_step(batch_size).items():
                logs[key].append(value)
        self._n_updates += gradient_steps
        self._record_means(logs)

    def _gradient_step(self, batch_size: int) -> dict[str, float]:
        raise NotImplementedError

    def _minimise(self, loss: th.Tensor) -> None:
        """One step of every optimizer of the policy on ``loss``."""
        optimizers = self._optimizers()
        for optimizer in optimizers:
            optimizer.zero_grad(set_to_none=True)
        loss.backward()
        for optimizer in optimizers:
            optimizer.step()
