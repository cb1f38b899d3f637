"""Instruments for goal-reaching training: what to look at when seeds end well and badly.

``GoalDiagnostics`` is a callback; every ``eval_freq`` env steps it records, into the SB3 logger
(``diagnostics/...``) and its ``history``:

- ``success_rate`` and ``final_distance`` of ``n_episodes`` greedy episodes with fixed seeds;
- ``action_share_<a>``: how often each action is greedy on fixed probe (observation, goal) pairs, and
  ``action_changed``: the share of probes whose greedy action changed since the previous evaluation; with Box
  actions instead ``action_saturation``: the share of the greedy action components on the probes at the bounds
  (beyond 0.99 of the half-range), for any algorithm (a saturated actor's gradient vanishes);
- for a policy with per-action scores (``action_scores``: GCSL-NF's Q logits), ``greedy_score``: the median
  over the probes of the greedy action's score, and ``score_margin``: the median gap to the runner-up (Q logits
  far below 0 with small margins: sigmoids saturated at 0, where BCE no longer moves them);
- for a model with a learned distance (GCSL-NF), ``target_near`` / ``target_far``: the mean L_o target
  p(s_T, g) of replayed episodes whose final achieved goal lies within the env's success threshold of their
  goal, and of the others (``near_share``: how many are near);
- where the env knows its shortest paths (``shortest_path_lengths``: point mass, obstacle, four-room),
  ``distance_rank_correlation``: Spearman's correlation of 1 - p(x, x') with the path length over random
  pairs of states (1: p ranks pairs exactly as the geometry does).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import gymnasium as gym
import numpy as np
import torch as th
from scipy.stats import spearmanr
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

from sb3_gcslnf.common.evaluation import as_trained, evaluate_final_distance

if TYPE_CHECKING:
    from sb3_gcslnf.common.goal_algorithm import GoalConditionedAlgorithm


class GoalDiagnostics(BaseCallback):
    """:param env_id: the registered env the model trains on (evaluations and probes use fresh copies).
    :param eval_freq: env steps between two records.
    :param n_episodes: greedy evaluation episodes per record.
    :param n_probes: fixed (observation, goal) pairs for the action statistics and the rank correlation.
    :param seed: seed of the evaluation episodes and of the probes.
    :param env_kwargs: keyword arguments of the env (its reading), as training made it.
    """

    def __init__(
        self,
        env_id: str,
        eval_freq: int = 2_500,
        n_episodes: int = 20,
        n_probes: int = 512,
        seed: int = 10_000,
        env_kwargs: dict[str, Any] | None = None,
    ):
        super().__init__()
        self.env_id, self.eval_freq, self.n_episodes, self.seed = env_id, eval_freq, n_episodes, seed
        self.env_kwargs = dict(env_kwargs or {})
        self.probes = probe_observations(env_id, n_probes, seed, self.env_kwargs)
        self.history: list[dict[str, Any]] = []
        self._previous_actions: np.ndarray | None = None

    def _on_step(self) -> bool:
        if self.num_timesteps % self.eval_freq == 0:
            record = {"steps": self.num_timesteps, **self.measure()}
            self.history.append(record)
            for key, value in record.items():
                self.logger.record(f"diagnostics/{key}", value)
        return True

    def measure(self) -> dict[str, float]:
        """A greedy evaluation and the ``extras``."""
        env = as_trained(self.model, make_vec_env(self.env_id, n_envs=1, seed=self.seed, env_kwargs=self.env_kwargs))
        finals = evaluate_final_distance(self.model, env, self.n_episodes)
        record = {"success_rate": float(finals["is_success"].mean()), "final_distance": float(finals["distance"].mean())}
        return {**record, **self.extras()}

    def extras(self) -> dict[str, float]:
        """The action statistics and, for a model with a distance, its targets and rank correlation."""
        record = self._action_statistics()
        distance = getattr(self.model, "distance", None)
        if distance is not None and getattr(self.model, "replay_buffer", None) is not None:
            record.update(self._targets(distance))
            record.update(self._rank_correlation(distance))
        return record

    def _action_statistics(self) -> dict[str, float]:
        if isinstance(self.model.action_space, gym.spaces.Box):
            return self._saturation(self.model.action_space)
        if not isinstance(self.model.action_space, gym.spaces.Discrete):
            return {}
        actions = self._greedy_actions()
        shares = np.bincount(actions, minlength=int(self.model.action_space.n)) / len(actions)
        record = {f"action_share_{action}": float(share) for action, share in enumerate(shares)}
        record.update(self._scores())
        if self._previous_actions is not None:
            record["action_changed"] = float(np.mean(actions != self._previous_actions))
        self._previous_actions = actions
        return record

    def _greedy_actions(self) -> np.ndarray:
        """The greedy actions on the probes (normalised as the model trained, where it trains through VecNormalize)."""
        normalization = self.model.get_vec_normalize_env()
        probes = self.probes if normalization is None else normalization.normalize_obs(self.probes)
        return self.model.predict(probes, deterministic=True)[0]

    def _saturation(self, space: gym.spaces.Box) -> dict[str, float]:
        """Box actions, any algorithm: the share of the greedy action components on the probes that lie at the
        bounds (beyond 0.99 of the half-range from the centre)."""
        actions = np.asarray(self._greedy_actions(), dtype=np.float64)
        scaled = 2.0 * (actions - space.low) / (space.high - space.low) - 1.0
        return {"action_saturation": float(np.mean(np.abs(scaled) > 0.99))}

    def _scores(self) -> dict[str, float]:
        if not hasattr(self.model.policy, "action_scores"):
            return {}
        top = top_two_scores(self.model.policy, self.probes)
        return {"greedy_score": float(np.median(top[:, 0])), "score_margin": float(np.median(top[:, 0] - top[:, 1]))}

    def _targets(self, distance: Any) -> dict[str, float]:
        model = cast("GoalConditionedAlgorithm", self.model)  # extras() calls this for models with a distance and buffer
        buffer = model.replay_buffer
        if buffer.n_finished_episodes == 0:
            return {}
        rows = buffer.sample_original(512, model._vec_normalize_env)
        with th.no_grad():
            targets = distance.proximity(rows.final_achieved_goals, rows.desired_goals).cpu().numpy()
        ended = (rows.final_achieved_goals - rows.desired_goals).flatten(1).norm(dim=1).cpu().numpy()
        goal_env: Any = gym.make(self.env_id, **self.env_kwargs).unwrapped  # any goal env has a distance_threshold
        near = ended < goal_env.distance_threshold
        record = {"near_share": float(near.mean())}
        for name, chosen in (("target_near", near), ("target_far", ~near)):
            if chosen.any():
                record[name] = float(targets[chosen].mean())
        return record

    def _rank_correlation(self, distance: Any) -> dict[str, float]:
        env = gym.make(self.env_id, **self.env_kwargs).unwrapped
        if not hasattr(env, "shortest_path_lengths"):
            return {}
        x, x_prime = self.probes["achieved_goal"], self.probes["desired_goal"]
        with th.no_grad():
            proximity = distance.proximity(th.as_tensor(x), th.as_tensor(x_prime)).cpu().numpy()
        correlation = spearmanr(1 - proximity, env.shortest_path_lengths(x, x_prime)).statistic
        return {"distance_rank_correlation": float(correlation)}


def top_two_scores(policy: Any, observations: dict[str, np.ndarray]) -> np.ndarray:
    """The greedy and the runner-up per-action score (``policy.action_scores``) of each observation, shape (n, 2)."""
    observation, _ = policy.obs_to_tensor(observations)
    with th.no_grad():
        return policy.action_scores(observation).topk(2, dim=1).values.cpu().numpy()


def probe_observations(env_id: str, n: int, seed: int, env_kwargs: dict[str, Any] | None = None) -> dict[str, np.ndarray]:
    """``n`` (observation, goal) pairs from seeded resets: start and goal drawn as the env draws them."""
    env = gym.make(env_id, **(env_kwargs or {}))
    observations = [env.reset(seed=seed + i)[0] for i in range(n)]
    return {key: np.stack([observation[key] for observation in observations]) for key in observations[0]}
