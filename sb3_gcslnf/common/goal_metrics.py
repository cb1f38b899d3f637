"""The paper's metric for any goal env: each finished episode's final distance to the goal and its success, read
from one source for the evaluation (``evaluate_final_distance``), the training logs (``rollout/final_distance``,
``rollout/success_rate``) and rl-zoo3 (its evaluation callbacks, search objective and ``enjoy`` summary).

Final distance: the env's own ``info`` keys ending in ``distance`` (this package's envs report ``distance`` and
per-part ``*_distance`` keys), else ``||achieved_goal - desired_goal||`` (flattened, L2) of the final observation.
Success (under ``is_success``): ``info["is_success"]``, else ``info["success"]`` (e.g. PointMaze), else the env's
own ``compute_reward`` where its ``reward_type`` is ``"sparse"``: an episode succeeds when its final reward is the
one the env gives for reaching the goal exactly (0 in Fetch and this package's envs, 1 in PointMaze), else absent.
A source the env does not report itself is named once, in a warning at the first episode that uses it.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

GOAL_KEYS = ("achieved_goal", "desired_goal")
SUCCESS_KEYS = ("is_success", "success")


class GoalMetrics:
    """Reads the final distance and success of the episodes that finish in the columns of ``env``.

    :param env: the VecEnv whose episodes are read (its ``compute_reward``, ``reward_type`` and ``spec`` are asked for).
    :param normalized_by: the ``VecNormalize`` whose normalisation the final observations (``info["terminal_observation"]``)
        went through, undone before the goals are compared; None where they are raw.
    """

    def __init__(self, env: VecEnv, normalized_by: VecNormalize | None = None) -> None:
        self.env = env
        self.normalized_by = normalized_by
        self._said: set[str] = set()
        self._sparse: bool | None = None

    def final(self, info: dict[str, Any], column: int = 0) -> dict[str, float]:
        """The metrics of the episode that has just finished in ``column``, whose last step returned ``info``:
        each ``*distance`` (at least ``distance`` where the env has goals) and ``is_success`` (where it has a signal).

        :param info: the VecEnv's ``info`` of that step, with ``terminal_observation`` (the final observation).
        :param column: the env column the episode ran in.
        """
        finals = {key: float(value) for key, value in info.items() if key.endswith("distance")}
        goals = self._final_goals(info)
        if not finals and goals is not None:
            finals["distance"] = float(np.linalg.norm(np.ravel(goals[0] - goals[1])))
            self._say("distance", "reports no *distance in info: final distance is ||achieved_goal - desired_goal||", 3)
        success = self._success(info, goals, column)
        if success is not None:
            finals["is_success"] = success
        if not finals:
            raise ValueError(
                f"{self._name()} gives neither a final distance (no info key ending in 'distance', no "
                f"{' and '.join(map(repr, GOAL_KEYS))} in its final observation) nor a success (no "
                f"{' or '.join(map(repr, SUCCESS_KEYS))} in info, no compute_reward with reward_type='sparse'); "
                f"its last info has {', '.join(map(repr, info)) or 'no keys'}"
            )
        return finals

    def _final_goals(self, info: dict[str, Any]) -> tuple[np.ndarray, np.ndarray] | None:
        """The raw achieved and desired goal of the final observation, or None where it has no goals."""
        observation = info.get("terminal_observation")
        if not isinstance(observation, dict) or any(key not in observation for key in GOAL_KEYS):
            return None
        if self.normalized_by is not None:
            observation = self.normalized_by.unnormalize_obs(observation)
            assert isinstance(observation, dict)
        return tuple(np.asarray(observation[key], dtype=np.float64) for key in GOAL_KEYS)  # type: ignore[return-value]

    def _success(self, info: dict[str, Any], goals: tuple[np.ndarray, np.ndarray] | None, column: int) -> float | None:
        for key in SUCCESS_KEYS:
            if info.get(key) is not None:
                return float(info[key])
        if goals is None or not self._has_sparse_reward():
            return None
        desired = goals[1]  # the reward of the final achieved goal, and the one of reaching the goal exactly
        reward, at_goal = (self.env.env_method("compute_reward", goal, desired, info, indices=[column])[0] for goal in goals)
        self._say(
            "is_success",
            "reports no is_success or success in info: success is compute_reward(achieved_goal, desired_goal, info) "
            "equal to its reward at the goal (reward_type='sparse')",
            4,
        )
        return float(np.all(np.asarray(reward) == np.asarray(at_goal)))

    def _has_sparse_reward(self) -> bool:
        if self._sparse is None:
            self._sparse = (
                self.env.has_attr("compute_reward")
                and self.env.has_attr("reward_type")
                and self.env.get_attr("reward_type", indices=[0])[0] == "sparse"
            )
        return self._sparse

    def _name(self) -> str:
        spec = self.env.get_attr("spec", indices=[0])[0]
        return spec.id if getattr(spec, "id", None) else str(self.env.env_method("__str__", indices=[0])[0])

    def _say(self, metric: str, message: str, stacklevel: int) -> None:
        """Warn, once per metric, that it comes from another source than the env's own key (the warning points
        at ``stacklevel``: the code that called ``final``)."""
        if metric not in self._said:
            self._said.add(metric)
            warnings.warn(f"{self._name()} {message}", stacklevel=stacklevel)
