"""rl-zoo3's ``enjoy`` with the paper's metric: the mean final distance to the goal and the success rate of the
episodes it played, from ``GoalMetrics`` (rl-zoo3 itself prints the return, and the success rate only where the
env reports ``is_success``)."""

from __future__ import annotations

from collections import defaultdict
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, unwrap_vec_normalize

from sb3_gcslnf.common.goal_metrics import GoalMetrics


class FinalMetricsRecorder(VecEnvWrapper):
    """Passes ``venv`` through unchanged and keeps each finished episode's final distance(s) and success.

    :param venv: the env ``enjoy`` plays (rl-zoo3's test env, normalised or not: the metrics are on raw goals).
    """

    def __init__(self, venv: VecEnv) -> None:
        super().__init__(venv)
        self.metrics = GoalMetrics(venv, normalized_by=unwrap_vec_normalize(venv))
        self.finals: dict[str, list[float]] = defaultdict(list)
        self.unavailable: str | None = None  # why no metric is read (an env that is no goal env)

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> Any:
        observation, rewards, dones, infos = self.venv.step_wait()
        for column in np.flatnonzero(dones):
            if self.unavailable is None:
                try:
                    finals = self.metrics.final(infos[column], int(column))
                except ValueError as error:  # rl-zoo3 also enjoys envs without goals: leave them be
                    self.unavailable = str(error)
                    continue
                for key, value in finals.items():
                    self.finals[key].append(value)
        return observation, rewards, dones, infos

    def summary(self) -> str:
        """One line: the number of finished episodes, their mean final distance and success rate."""
        if self.unavailable is not None:
            return f"No final distance or success rate: {self.unavailable}"
        episodes = max((len(values) for values in self.finals.values()), default=0)
        if episodes == 0:
            return "No episode finished: no final distance or success rate (raise -n)"
        parts = [f"{episodes} episodes"]
        if "distance" in self.finals:
            distances = np.asarray(self.finals["distance"])
            parts.append(f"mean final distance {distances.mean():.4f} +/- {distances.std():.4f}")
        if "is_success" in self.finals:
            parts.append(f"success rate {100 * np.mean(self.finals['is_success']):.2f}%")
        return ", ".join(parts)


def enjoy_with_summary() -> None:
    """Run rl-zoo3's ``enjoy`` (arguments from ``sys.argv``) on its test env wrapped in a ``FinalMetricsRecorder``,
    then print the recorded summary."""
    import rl_zoo3.enjoy

    create_test_env = rl_zoo3.enjoy.create_test_env
    recorders: list[FinalMetricsRecorder] = []

    def recorded_test_env(*args: Any, **kwargs: Any) -> FinalMetricsRecorder:
        recorders.append(FinalMetricsRecorder(create_test_env(*args, **kwargs)))
        return recorders[-1]

    rl_zoo3.enjoy.create_test_env = recorded_test_env
    try:
        rl_zoo3.enjoy.enjoy()
    finally:
        rl_zoo3.enjoy.create_test_env = create_test_env
    for recorder in recorders:
        print(recorder.summary())
