"""rl-zoo3's evaluations for goal envs by the paper's metric, the greedy final distance to the goal: the
training runs' evaluation callback (best model and ``evaluations.npz``) and the hyperparameter search's. Both read
the distance and success from ``GoalMetrics`` (through ``evaluate_final_distance``), for any goal env."""

from __future__ import annotations

import os

import numpy as np
from rl_zoo3.callbacks import TrialEvalCallback
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env import sync_envs_normalization

from sb3_gcslnf.common.evaluation import evaluate_final_distance


def evaluate_and_log(callback: EvalCallback) -> tuple[np.ndarray, np.ndarray]:
    """The final distances and successes (empty where the env has no success signal) of ``callback``'s greedy
    evaluation episodes, with the eval env's normalisation synchronised to the training env's first;
    ``eval/final_distance`` and ``eval/success_rate`` are recorded.

    :param callback: an evaluation callback, SB3's or rl-zoo3's trial one (its ``eval_env``, ``n_eval_episodes``,
        ``deterministic``).
    """
    if callback.model.get_vec_normalize_env() is not None:
        sync_envs_normalization(callback.training_env, callback.eval_env)
    finals = evaluate_final_distance(callback.model, callback.eval_env, callback.n_eval_episodes, callback.deterministic)
    if "distance" not in finals:
        raise ValueError(
            f"rl-zoo3's evaluation here ranks runs by the final distance to the goal, and the eval env reports none "
            f"(it has {', '.join(finals)}): give its observations 'achieved_goal' and 'desired_goal', or info['distance']"
        )
    distances, success = finals["distance"], finals.get("is_success", np.zeros(0))
    callback.logger.record("eval/final_distance", float(distances.mean()))
    if len(success):
        callback.logger.record("eval/success_rate", float(success.mean()))
    return distances, success


class FinalDistanceEvalCallback(EvalCallback):
    """SB3's ``EvalCallback`` by the mean final distance to the goal over ``n_eval_episodes`` greedy episodes
    instead of the return: the best model is the closest one; ``eval/final_distance`` and ``eval/success_rate``
    are logged; ``evaluations.npz`` holds ``final_distance`` (per evaluation and episode) and, for rl-zoo3's own
    plots, ``results`` = minus the distance (rl-zoo3 maximises)."""

    def _on_step(self) -> bool:
        if self.eval_freq <= 0 or self.n_calls % self.eval_freq != 0:
            return True
        distances, success = evaluate_and_log(self)
        if self.log_path is not None:
            self.evaluations_timesteps.append(self.num_timesteps)
            self.evaluations_results.append(list(-distances))
            self.evaluations_successes.append(list(success))
            results = np.array(self.evaluations_results)
            np.savez(self.log_path, timesteps=self.evaluations_timesteps, results=results, final_distance=-results,
                     successes=self.evaluations_successes)  # fmt: skip
        distance = float(distances.mean())
        self.last_mean_reward = -distance
        self.logger.record("time/total_timesteps", self.num_timesteps, exclude="tensorboard")
        self.logger.dump(self.num_timesteps)
        continue_training = True
        if -distance > self.best_mean_reward:
            self.best_mean_reward = -distance
            if self.best_model_save_path is not None:
                self.model.save(os.path.join(self.best_model_save_path, "best_model"))
            if self.callback_on_new_best is not None:
                continue_training = self.callback_on_new_best.on_step()
        if self.callback is not None:
            continue_training = continue_training and self._on_event()
        return continue_training


class FinalDistanceTrialEvalCallback(TrialEvalCallback):
    """rl-zoo3's trial callback, evaluating by the mean final distance to the goal over ``n_eval_episodes``
    episodes instead of the return (which these algorithms do not use). rl-zoo3 maximises
    ``last_mean_reward``, so it holds minus that distance; ``eval/final_distance`` and ``eval/success_rate`` are
    logged."""

    def _on_step(self) -> bool:
        if self.eval_freq <= 0 or self.n_calls % self.eval_freq != 0:
            return True
        distances, _ = evaluate_and_log(self)
        self.last_mean_reward = -float(distances.mean())
        self.eval_idx += 1
        self.trial.report(self.last_mean_reward, self.eval_idx)
        if self.trial.should_prune():
            self.is_pruned = True
            return False
        return True
