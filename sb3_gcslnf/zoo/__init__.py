"""rl-zoo3 for every algorithm of the package.

    python -m sb3_gcslnf.zoo train|enjoy|record_video|optimize [rl-zoo3's own arguments]

(or the console script ``sb3_gcslnf.zoo``) registers ``sb3_gcslnf.ALGORITHMS``, their Optuna samplers and
a final-distance objective with rl-zoo3, then runs rl-zoo3's own entry point.
"""

from sb3_gcslnf.zoo.launcher import COMMANDS, main, register_with_zoo

__all__ = ["COMMANDS", "main", "register_with_zoo"]
