"""What the package knows about each environment, declared next to the env in its own module.

Each env module defines its :class:`EnvEntry` (Fetch defines two); ``sb3_gcslnf.envs``
collects them into ``ENVIRONMENTS`` and registers them with Gymnasium. Benchmarks,
examples and tests read horizons, reported metrics and scripted policies from there.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gymnasium.envs.registration import register, registry

# A scripted controller: ``policy(env.unwrapped, obs) -> action``; it takes its env's own class, hence Any.
ScriptedPolicy = Callable[[Any, dict], Any]


@dataclass(frozen=True)
class EnvEntry:
    """One registered environment.

    :param id: Gymnasium id, e.g. ``"sb3_gcslnf/PointMass-v0"``.
    :param entry_point: ``"module:callable"`` that builds the bare env.
    :param max_episode_steps: the horizon T (the registration's time limit).
    :param table_metrics: ``info`` keys whose final-step values the paper's table 3 / 4 row
        reports, in the paper's order.
    :param scripted_policy: a simple near-optimal controller, called as ``policy(env.unwrapped, obs)``;
        None when the env has none.
    :param scripted_policy_name: how benchmark tables name ``scripted_policy``.
    :param initial_bias_action: the action the initial-bias protocol (paper section 5.1.2) pushes up,
        None where the protocol does not apply.
    :param extra: the pip extra the env needs (``"robotics"``), None for the core dependencies.
    :param episode_kind_key: an ``info`` key that sorts episodes into kinds (the obstacle env's ``"route"``), for
        evaluations that report each kind apart; None where the env has none.
    :param episode_kinds: the values of ``episode_kind_key``, in the order reports list them.
    """

    id: str
    entry_point: str
    max_episode_steps: int
    table_metrics: tuple[str, ...]
    scripted_policy: ScriptedPolicy | None = None
    scripted_policy_name: str = ""
    initial_bias_action: int | None = None
    extra: str | None = None
    episode_kind_key: str | None = None
    episode_kinds: tuple[str, ...] = ()

    def __post_init__(self):
        if self.max_episode_steps <= 0:
            raise ValueError(f"{self.id}: max_episode_steps must be positive, got {self.max_episode_steps}")
        if not self.table_metrics:
            raise ValueError(f"{self.id}: table_metrics must name at least one info key")
        if self.scripted_policy is not None and not self.scripted_policy_name:
            raise ValueError(f"{self.id}: a scripted_policy needs a scripted_policy_name")
        if (self.episode_kind_key is None) != (not self.episode_kinds):
            raise ValueError(f"{self.id}: episode_kind_key and episode_kinds go together")

    @property
    def name(self) -> str:
        """The id without namespace and version, e.g. ``"PointMass"`` (table rows, file names)."""
        return self.id.split("/")[-1].removesuffix("-v0")

    def register(self) -> None:
        """Register the env with Gymnasium unless its id is already taken."""
        if self.id not in registry:
            register(id=self.id, entry_point=self.entry_point, max_episode_steps=self.max_episode_steps)
