"""Checks of constructor arguments, one rule per argument name, with errors that name the argument and its range.

Every algorithm of the package checks its arguments with ``check_hyperparameters`` before building anything, and a
loaded model its restored ones; the HER factories check SB3's arguments the same way, and the rl-zoo3 launcher a
yml file's values before training. A name has one meaning throughout the package, so one rule serves every
algorithm, with one wording.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Mapping
from typing import Any

Rule = Callable[[Any], str | None]  # the value -> what is wrong with it, or None


def _real(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def _integer(value: Any) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def integer(minimum: int) -> Rule:
    return lambda value: None if _integer(value) and value >= minimum else f"must be an integer >= {minimum}"


def optional(rule: Rule) -> Rule:
    return lambda value: None if value is None else (None if rule(value) is None else f"{rule(value)} or None")


def real(low: float, high: float = math.inf, low_open: bool = False, high_open: bool = False) -> Rule:
    """A finite real number in the interval from ``low`` to ``high`` (closed unless said open)."""
    brackets = ("(" if low_open else "[", ")" if high_open or high == math.inf else "]")
    interval = f"{brackets[0]}{low:g}, {'inf' if high == math.inf else f'{high:g}'}{brackets[1]}"

    def check(value: Any) -> str | None:
        if not _real(value):
            return f"must be a finite real number in {interval}"
        above = value > low if low_open else value >= low
        below = value < high if high_open else value <= high
        return None if above and below else f"must be in {interval}"

    return check


def _learning_rate(value: Any) -> str | None:
    if callable(value):
        return None
    return None if _real(value) and value > 0 else "must be a finite real number > 0, or a schedule (a callable)"


def _train_freq(value: Any) -> str | None:
    if _integer(value) and value >= 1:
        return None
    pair = isinstance(value, (list, tuple)) and len(value) == 2
    unit = getattr(pair and value[1], "value", pair and value[1])  # SB3's TrainFreq, as a loaded model holds it
    if pair and _integer(value[0]) and value[0] >= 1 and unit in ("step", "episode"):
        return None
    return 'must be an integer >= 1 or a pair (n >= 1, "step" or "episode")'


def _future_discount(value: Any) -> str | None:
    if isinstance(value, str) and value == "auto":
        return None
    return optional(real(0.0, 1.0, low_open=True, high_open=True))(value)


def _gradient_steps(value: Any) -> str | None:
    return None if _integer(value) and (value >= 1 or value == -1) else "must be an integer >= 1, or -1 (one per env step)"


def _seed(value: Any) -> str | None:
    fits = value is None or (_integer(value) and 0 <= value < 2**32)
    return None if fits else "must be an integer in [0, 2**32 - 1] (numpy's seeds) or None"


def _net_arch(value: Any) -> str | None:
    sizes = value is None or (isinstance(value, (list, tuple)) and all(_integer(size) and size >= 1 for size in value))
    return None if sizes else "must be a list of hidden layer sizes (integers >= 1) or None"


def _keyword_arguments(value: Any) -> str | None:
    plain = value is None or (isinstance(value, Mapping) and all(isinstance(key, str) for key in value))
    return None if plain else "must be a mapping of keyword arguments (in a yml file a nested mapping, not a string) or None"


_TUNED = 'must be a finite real number >= 0, "auto" or "auto_<initial value > 0>"'


def _tuned_ent_coef(value: Any) -> str | None:
    """SB3's SAC and sb3-contrib's TQC: a fixed coefficient >= 0, or ``"auto"`` / ``"auto_<initial value>"`` (tuned)."""
    if isinstance(value, str):
        parts = value.split("_")  # SB3 reads the initial value as its second part
        try:
            initial = float(parts[1]) if parts[0] == "auto" and len(parts) == 2 else (1.0 if value == "auto" else math.nan)
        except ValueError:
            initial = math.nan
        return None if math.isfinite(initial) and initial > 0 else _TUNED
    return None if _real(value) and value >= 0 else _TUNED


RULES: dict[str, Rule] = {
    # SB3's off-policy arguments
    "learning_rate": _learning_rate,
    "buffer_size": integer(1),
    "learning_starts": integer(0),
    "batch_size": integer(1),
    "gamma": real(0.0, 1.0),
    "tau": real(0.0, 1.0, low_open=True),
    "train_freq": _train_freq,
    "gradient_steps": _gradient_steps,
    "target_update_interval": integer(1),
    "exploration_fraction": real(0.0, 1.0),
    "exploration_initial_eps": real(0.0, 1.0),
    "exploration_final_eps": real(0.0, 1.0),
    "max_grad_norm": real(0.0, low_open=True),
    "policy_delay": integer(1),
    "target_policy_noise": real(0.0),
    "n_timesteps": integer(1),  # rl-zoo3's budget
    "total_timesteps": integer(1),  # learn()'s budget
    "seed": _seed,
    "net_arch": _net_arch,  # policy_kwargs' (checked where the package's policies are built)
    # the package's algorithms
    "alpha": real(0.0),
    "beta_plus": real(0.0),
    "beta_original": real(0.0),
    "distance_interval": integer(1),
    "original_batch_fraction": real(0.0, 1.0, low_open=True, high_open=True),
    "random_episodes": integer(0),
    "episode_length": optional(integer(1)),
    "clip_max": real(0.0, low_open=True),
    "max_percentile": real(0.0, 100.0),
    "low_weight": real(0.0, 1.0),
    "relabel_fraction": real(0.0, 1.0),
    "future_discount": _future_discount,  # "auto": GCSL-NF's choice by action space
    "ent_coef": real(0.0),
    "importance_clip": optional(real(0.0, low_open=True)),
    "logsumexp_coef": real(0.0),
    "distance_kwargs": _keyword_arguments,
    # the goal envs' arguments, as a yml file's env_kwargs gives them (the envs check their own)
    "distance_threshold": real(0.0, low_open=True),
}
#: the rules of SB3's SAC and sb3-contrib's TQC, whose ent_coef may also be tuned ("auto", "auto_0.1")
ENTROPY_TUNED_RULES: dict[str, Rule] = {**RULES, "ent_coef": _tuned_ent_coef}


def check_hyperparameters(
    owner: str, values: Mapping[str, Any], skip: Iterable[str] = (), rules: Mapping[str, Rule] = RULES
) -> None:
    """Raise a ValueError naming the first argument of ``values`` that breaks its rule in ``rules`` (``RULES``, or
    ``ENTROPY_TUNED_RULES`` for SAC and TQC; names without a rule, and those in ``skip``, pass):
    "GCSLNF: batch_size must be an integer >= 1, got 0"."""
    skipped = set(skip)
    for name, value in values.items():
        rule = rules.get(name)
        problem = None if rule is None or name in skipped else rule(value)
        if problem is not None:
            raise ValueError(f"{owner}: {name} {problem}, got {value!r}")
