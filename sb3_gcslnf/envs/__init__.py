"""The paper's environments, registered with Gymnasium under ``sb3_gcslnf/...``."""

from gymnasium.envs.registration import register, registry

from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.point_mass import PointMassEnv

# id -> (entry point, horizon T)
ENVIRONMENTS = {
    "sb3_gcslnf/PointMass-v0": ("sb3_gcslnf.envs.point_mass:PointMassEnv", 50),
}


def register_envs() -> None:
    """Register every environment once; importing ``sb3_gcslnf`` calls this."""
    for env_id, (entry_point, horizon) in ENVIRONMENTS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, max_episode_steps=horizon)


__all__ = ["ENVIRONMENTS", "GoalEnv", "PointMassEnv", "register_envs"]
