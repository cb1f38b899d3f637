"""The random warm-up of GCSL and W-GCSL: a number of random trajectories before the policy acts."""

from __future__ import annotations

from stable_baselines3.common.vec_env import VecEnv


def random_warmup_steps(env: VecEnv | None, random_episodes: int, episode_length: int | None) -> int:
    """SB3's ``learning_starts`` for ``random_episodes`` trajectories of random actions (over all env columns):
    ``random_episodes * T``, with T = ``episode_length`` or the env's ``spec.max_episode_steps``.
    Without env and T (as in ``load``, which then restores the saved ``learning_starts``) it returns 0."""
    if random_episodes == 0 or (env is None and episode_length is None):
        return 0
    if episode_length is None:
        assert env is not None  # excluded by the early return above
        spec = env.get_attr("spec", indices=[0])[0]
        episode_length = getattr(spec, "max_episode_steps", None)
    if episode_length is None:
        raise ValueError("random_episodes > 0 needs the episode length: pass episode_length or an env with a TimeLimit spec")
    return random_episodes * episode_length
