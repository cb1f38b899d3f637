"""The objective of rl-zoo3's hyperparameter search for goal envs: the paper's greedy final distance."""

from __future__ import annotations

from rl_zoo3.callbacks import TrialEvalCallback

from sb3_gcslnf.common.evaluation import evaluate_final_distance


class FinalDistanceTrialEvalCallback(TrialEvalCallback):
    """rl-zoo3's trial callback, evaluating by the mean final distance to the goal over ``n_eval_episodes``
    episodes instead of the return (which these algorithms do not use). rl-zoo3 maximises
    ``last_mean_reward``, so it holds minus that distance; ``eval/final_distance`` is logged."""

    def _on_step(self) -> bool:
        if self.eval_freq <= 0 or self.n_calls % self.eval_freq != 0:
            return True
        finals = evaluate_final_distance(self.model, self.eval_env, self.n_eval_episodes, self.deterministic)
        distance = float(finals["distance"].mean())
        self.logger.record("eval/final_distance", distance)
        self.last_mean_reward = -distance
        self.eval_idx += 1
        self.trial.report(self.last_mean_reward, self.eval_idx)
        if self.trial.should_prune():
            self.is_pruned = True
            return False
        return True
