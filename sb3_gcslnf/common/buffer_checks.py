"""The replay buffer an algorithm of the package is given: its class and its keyword arguments, with errors that name
the problem (and, for HerReplayBuffer's arguments, this package's equivalent)."""

from __future__ import annotations

import inspect
from typing import Any

from sb3_gcslnf.common.episode_buffer import EpisodeReplayBuffer

#: HerReplayBuffer's arguments, and where this package's algorithms take what they do
HER_KWARGS_HINT = {
    "n_sampled_goal": "the share of relabelled rows: GCSLNF(original_batch_fraction=...), WGCSL/HerA2C(relabel_fraction=...)",
    "goal_selection_strategy": "how far ahead relabelled goals lie: GCSLNF/GCSL/ContrastiveRL(future_discount=...)",
    "copy_info_dict": "nothing: the package's algorithms compute no reward from infos",
}


def check_replay_buffer(
    given: Any, required: type[EpisodeReplayBuffer], kwargs: dict[str, Any] | None
) -> type[EpisodeReplayBuffer]:
    """``given`` (None: ``required``) if it is ``required`` or a subclass and takes every key of ``kwargs``; else a
    ValueError naming the class or the key."""
    buffer_class = given or required
    if not (isinstance(buffer_class, type) and issubclass(buffer_class, required)):
        raise ValueError(f"replay_buffer_class must be a {required.__name__} (sub)class, got {buffer_class!r}")
    accepted = set(inspect.signature(buffer_class).parameters) - {"self", "buffer_size", "observation_space",
                                                                            "action_space", "device", "n_envs"}  # fmt: skip
    for key in kwargs or {}:
        if key in HER_KWARGS_HINT:
            raise ValueError(f"replay_buffer_kwargs {key!r} is HerReplayBuffer's; here it is {HER_KWARGS_HINT[key]}")
        if key not in accepted:
            raise ValueError(f"replay_buffer_kwargs {key!r}: {buffer_class.__name__} takes {', '.join(sorted(accepted))}")
    return buffer_class
