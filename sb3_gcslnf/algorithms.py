"""The registry of algorithms: every algorithm of the paper's tables, declared once.

``ALGORITHMS[name].make(env, **kwargs)`` builds a model (the package's classes with their
``"MultiInputPolicy"``, SB3's DQN / DDPG + HER with the paper's settings, or the extra columns beside
the paper's: SB3's DQN and sb3-contrib's TQC + HER with rl-zoo3's settings); benchmarks, the rl-zoo3
launcher and the experiment grid take their lists from here. A new algorithm is one folder plus one entry.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from gymnasium import spaces
from sb3_contrib import TQC
from stable_baselines3 import DDPG, DQN
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_gcslnf.crl import ContrastiveRL
from sb3_gcslnf.gcsl import GCSL
from sb3_gcslnf.gcslnf import GCSLNF
from sb3_gcslnf.her import (
    LearnedRewardDDPG,
    LearnedRewardDQN,
    make_her_ddpg,
    make_her_ddpg_learned_reward,
    make_her_dqn,
    make_her_dqn_learned_reward,
    make_her_dqn_tuned,
    make_her_tqc,
)
from sb3_gcslnf.her_a2c import HerA2C
from sb3_gcslnf.wgcsl import WGCSL


@dataclass(frozen=True)
class AlgorithmEntry:
    """How to build one algorithm and what it needs.

    :param name: the registry key (also the rl-zoo3 ``--algo`` name).
    :param paper_name: its column in Tables 3-4 (the paper's, or an extra column beside them).
    :param model_class: the class whose ``load`` restores a saved model.
    :param make: ``make(env, **kwargs)`` builds a model on a goal env (or env id).
    :param action_spaces: the action space types it supports.
    :param env_kwargs: keyword arguments the env must be made with (the HER baselines need the paper's
        reward -||s - g||: ``reward_type="l2"``).
    """

    name: str
    paper_name: str
    model_class: type[BaseAlgorithm]
    make: Callable[..., BaseAlgorithm]
    action_spaces: tuple[type[spaces.Space], ...]
    env_kwargs: dict[str, Any] = field(default_factory=dict)

    def supports(self, action_space: spaces.Space) -> bool:
        """Whether the algorithm has a policy for ``action_space``."""
        return isinstance(action_space, self.action_spaces)


def _package_algorithm(name: str, paper_name: str, model_class: Any) -> AlgorithmEntry:
    """An entry for one of this package's classes: ``make(env, **kwargs)`` = ``cls("MultiInputPolicy", env, **kwargs)``."""
    make = functools.partial(model_class, "MultiInputPolicy")
    return AlgorithmEntry(name, paper_name, model_class, make, model_class.supported_action_spaces())


#: name -> how to build the algorithm: every column of the paper's Tables 3-4, and the extra ones beside them
ALGORITHMS: dict[str, AlgorithmEntry] = {
    entry.name: entry
    for entry in (
        _package_algorithm("gcslnf", "GCSL-NF", GCSLNF),
        _package_algorithm("gcsl", "GCSL", GCSL),
        _package_algorithm("wgcsl", "W-GCSL", WGCSL),
        _package_algorithm("her_a2c", "HER A2C", HerA2C),
        _package_algorithm("crl", "CGCRL", ContrastiveRL),
        AlgorithmEntry("her_dqn", "HER DQN", DQN, make_her_dqn, (spaces.Discrete,), {"reward_type": "l2"}),
        AlgorithmEntry("her_ddpg", "HER DDPG", DDPG, make_her_ddpg, (spaces.Box,), {"reward_type": "l2"}),
        # extra columns, not the paper's: what a user of the SB3 ecosystem would pick (rl-zoo3's settings)
        AlgorithmEntry("her_dqn_tuned", "HER DQN (tuned)", DQN, make_her_dqn_tuned, (spaces.Discrete,), {"reward_type": "l2"}),
        AlgorithmEntry("her_tqc", "TQC + HER", TQC, make_her_tqc, (spaces.Box,), {"reward_type": "l2"}),
        # HER rewarded by the learned distance p_phi instead of -||s - g||: the env's reward is never read
        AlgorithmEntry(
            "her_dqn_learned", "HER DQN (p_phi reward)", LearnedRewardDQN, make_her_dqn_learned_reward, (spaces.Discrete,)
        ),
        AlgorithmEntry(
            "her_ddpg_learned", "HER DDPG (p_phi reward)", LearnedRewardDDPG, make_her_ddpg_learned_reward, (spaces.Box,)
        ),
    )
}
