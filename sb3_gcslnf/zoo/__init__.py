"""rl-zoo3 for every algorithm of the package.

    python -m sb3_gcslnf.zoo train|enjoy|record_video|optimize [rl-zoo3's own arguments]
    python -m sb3_gcslnf.zoo plot --algo ALGO --env ID -f logs   # curves by final distance

(or the console script ``sb3_gcslnf.zoo``) registers ``sb3_gcslnf.ALGORITHMS`` and the zoo's SAC + HER columns
(``suite.ZOO_ALGORITHMS``), their Optuna samplers and the final-distance evaluations (best model, search objective)
with rl-zoo3, then runs rl-zoo3's own entry point. The package's files ``hyperparams/<algo>.yml`` hold entries for
the package's envs and for gymnasium-robotics' goal tasks (``suite.ROBOTICS_SUITE``: Fetch, PointMaze, AntMaze),
whose ids it registers when ``--env`` names one.
"""

from sb3_gcslnf.zoo.launcher import COMMANDS, main, register_with_zoo

__all__ = ["COMMANDS", "main", "register_with_zoo"]
