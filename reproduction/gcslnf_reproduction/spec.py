"""What one run of the grid is (``RunSpec``), checked when it is made, and the model it trains."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
from stable_baselines3.common.base_class import BaseAlgorithm

from gcslnf_reproduction.paths import check_name, inside
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.initial_bias import apply_initial_bias
from sb3_gcslnf.envs import ENVIRONMENTS

# the evaluation episodes' reset seeds: the same goals at every point of every curve (a row whose curve plays the
# first episodes of its final evaluation, ``TableRow.curve_on_final_set``, takes FINAL_SEED for both)
CURVE_SEED = 10_000
FINAL_SEED = 20_000
SEED_LIMIT = 2**32  # numpy's seeds: 0 <= seed < 2**32


def check_count(name: str, value: Any, minimum: int = 1, limit: int | None = None) -> None:
    """Raise a ValueError naming ``name`` unless ``value`` is an int >= ``minimum`` (and < ``limit`` if given)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if limit is not None and value >= limit:
        raise ValueError(f"{name} must be an integer < {limit} (numpy's seed range), got {value!r}")


def check_pairs(name: str, pairs: Any) -> None:
    """Raise a ValueError naming ``name`` unless ``pairs`` is a tuple of (keyword, value) pairs, each keyword an
    identifier."""
    if not isinstance(pairs, tuple):
        raise ValueError(f"{name} must be a tuple of (name, value) pairs, got {pairs!r}")
    for pair in pairs:
        if not (isinstance(pair, tuple) and len(pair) == 2 and isinstance(pair[0], str) and pair[0].isidentifier()):
            raise ValueError(f"{name} must be (name, value) pairs whose names are identifiers, got {pair!r}")


@dataclass(frozen=True)
class RunSpec:
    """What one run is.

    :param algo: a name of ``sb3_gcslnf.ALGORITHMS``.
    :param row: a name of ``gcslnf_reproduction.tables.ROWS``.
    :param seed: the model's seed, 0 <= seed < 2**32 (numpy's range).
    :param steps: env steps (the row's budget), >= 1.
    :param eval_freq: env steps between two points of the learning curve (and two checkpoints), >= 1.
    :param eval_episodes: greedy episodes per point of the curve, >= 1.
    :param final_episodes: greedy episodes of the final evaluation, >= 1; None: the row's (``TableRow.final_episodes``).
    :param variant: the name of a sweep's setting ("": the defaults): letters, digits, "_" and "-" (it names files).
    :param overrides: the variant's constructor arguments, as (name, value) pairs.
    :param env_overrides: the env's keyword arguments of the variant (an env reading, e.g. ``(("brake", "stop"),)``),
        as (name, value) pairs: training and every evaluation use them.
    :param keep_model: also save the trained model beside the result file (``<name>.zip``, and its VecNormalize
        statistics as ``<name>.vecnormalize.pkl`` where it has them), for figures that need the networks.
    """

    algo: str
    row: str
    seed: int
    steps: int
    eval_freq: int = 2_500
    eval_episodes: int = 20
    final_episodes: int | None = None
    variant: str = ""
    overrides: tuple[tuple[str, Any], ...] = ()
    keep_model: bool = False
    env_overrides: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        check_name("algo", self.algo)
        check_name("row", self.row)
        check_name("variant", self.variant, empty=True)
        if self.algo not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {self.algo!r}; the algorithms are {', '.join(ALGORITHMS)}")
        if self.row not in ROWS:
            raise ValueError(f"unknown row {self.row!r}; the rows are {', '.join(ROWS)}")
        check_pairs("overrides", self.overrides)
        check_pairs("env_overrides", self.env_overrides)
        check_count("seed", self.seed, minimum=0, limit=SEED_LIMIT)
        if self.final_episodes is None:
            object.__setattr__(self, "final_episodes", ROWS[self.row].final_episodes)
        for name in ("steps", "eval_freq", "eval_episodes", "final_episodes"):
            check_count(name, getattr(self, name))

    @classmethod
    def of(cls, configuration: dict[str, Any]) -> RunSpec:
        """The spec a result's recorded ``configuration`` was run with (its overrides as recorded, in JSON form)."""
        fields = {name: configuration[name] for name in cls.__dataclass_fields__ if name in configuration}
        for name in ("overrides", "env_overrides"):
            fields[name] = tuple(tuple(pair) for pair in fields.get(name, ()))
        return cls(**fields)

    @property
    def label(self) -> str:
        """The algorithm and its variant, e.g. ``gcslnf`` or ``gcslnf-batch512``."""
        return f"{self.algo}-{self.variant}" if self.variant else self.algo

    @property
    def curve_seed(self) -> int:
        """The reset seed of the first episode of each curve point: the final evaluation's where the row asks."""
        return FINAL_SEED if ROWS[self.row].curve_on_final_set else CURVE_SEED

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The keyword arguments the run's training env is made with: the algorithm's (the HER baselines' reward)
        and the reading's (``env_overrides``)."""
        return {**ALGORITHMS[self.algo].env_kwargs, **dict(self.env_overrides)}

    @property
    def name(self) -> str:
        return f"{self.row}__{self.label}__seed{self.seed}"

    def result_file(self, results: Path) -> Path:
        """``<results>/<row>/<name>.json``, checked inside ``results``."""
        return inside(results, results / self.row / f"{self.name}.json")

    def checkpoint_folder(self, results: Path) -> Path:
        """``<results>/.checkpoints/<name>``, checked inside ``results``."""
        return inside(results, results / ".checkpoints" / self.name)

    def lock_file(self, results: Path) -> Path:
        """``<results>/.locks/<name>.lock``, checked inside ``results``."""
        return inside(results, results / ".locks" / f"{self.name}.lock")


def build_model(spec: RunSpec, initial_bias: bool = True) -> BaseAlgorithm:
    """The algorithm with its paper defaults (and the row's exceptions) on the row's env; the initial bias
    applied where the row asks (unless ``initial_bias`` is False)."""
    entry, row = ALGORITHMS[spec.algo], ROWS[spec.row]
    env = gym.make(row.env_id, **spec.env_kwargs)
    model = entry.make(env, seed=spec.seed, **{**row.algorithm_kwargs.get(spec.algo, {}), **dict(spec.overrides)})
    if row.initial_bias and initial_bias:
        action = ENVIRONMENTS[row.env_id].initial_bias_action
        assert action is not None, f"{row.env_id} names no initial-bias action"
        apply_initial_bias(model, action)
    return model
