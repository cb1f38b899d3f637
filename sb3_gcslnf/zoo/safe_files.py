"""What this package's zoo lets rl-zoo3 read: yml files loaded without Python tags but the few rl-zoo3 writes, and
the strings rl-zoo3 evaluates as Python and the names it imports checked against a small grammar first.

rl-zoo3 ``eval``s a few settings of a hyperparameter file or of a run's ``config.yml`` (``policy_kwargs:
"dict(net_arch=[64, 64])"``), imports and calls the classes others name (``env_wrapper``, ``callback``), and reads a
run's ``args.yml`` and ``config.yml`` with ``yaml.UnsafeLoader``: a crafted file runs code. The launcher checks a
hyperparameter file (``check_settings``) before training, and a run's files (``check_run_folder``) where rl-zoo3's
``enjoy`` and ``record_video`` find the run (``guard_run_files``), and refuses to go on, naming file, key and text.
"""

from __future__ import annotations

import ast
import functools
import importlib
import sys
from collections import OrderedDict
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch.nn.modules.activation
import yaml
from stable_baselines3 import HerReplayBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.vec_env import VecEnvWrapper
from torch import nn

from sb3_gcslnf.her.learned_reward import LearnedRewardHerReplayBuffer

#: the settings rl-zoo3 evaluates as Python where they are strings
EVALUATED = ("policy_kwargs", "replay_buffer_class", "replay_buffer_kwargs", "monitor_kwargs", "normalize")
#: the settings naming classes rl-zoo3 imports and calls (``policy`` where it holds a dot), each with its base class
IMPORTED: dict[str, type] = {"env_wrapper": gym.Wrapper, "vec_env_wrapper": VecEnvWrapper, "callback": BaseCallback,
                             "policy": BasePolicy}  # fmt: skip
TRUSTED_PACKAGES = ("gymnasium", "stable_baselines3", "sb3_contrib", "rl_zoo3", "sb3_gcslnf")
ACTIVATIONS = frozenset({*torch.nn.modules.activation.__all__, "Identity"})
NAMES = {"dict": dict, "HerReplayBuffer": HerReplayBuffer, "LearnedRewardHerReplayBuffer": LearnedRewardHerReplayBuffer}
GRAMMAR = (
    "dict(...) of literals, lists, tuples, numbers, strings, True/False/None, nn.<activation> (torch's), "
    "HerReplayBuffer and LearnedRewardHerReplayBuffer"
)
#: the classes a run's files may name with ``!!python/name:`` (rl-zoo3 writes a -params policy_kwargs' that way)
RUN_FILE_CLASSES: dict[str, type] = {
    f"{cls.__module__}.{cls.__qualname__}": cls
    for cls in (*(getattr(nn, name) for name in ACTIVATIONS), HerReplayBuffer, LearnedRewardHerReplayBuffer)
}


def _first_refused(node: ast.AST) -> ast.AST | None:
    """The first node of ``node`` outside ``GRAMMAR``, or None."""
    if isinstance(node, ast.Constant):
        return None if node.value is None or isinstance(node.value, (bool, int, float, str)) else node
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        number = isinstance(node.operand, ast.Constant) and type(node.operand.value) in (int, float)
        return None if number else node
    if isinstance(node, ast.Name):
        return None if node.id in NAMES else node
    if isinstance(node, ast.Attribute):
        activation = isinstance(node.value, ast.Name) and node.value.id == "nn" and node.attr in ACTIVATIONS
        return None if activation else node
    if isinstance(node, (ast.List, ast.Tuple)):
        children = list(node.elts)
    elif isinstance(node, ast.Dict) and all(key is not None for key in node.keys):
        children = [*node.keys, *node.values]  # type: ignore[list-item]  # no None: checked above
    elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        if any(keyword.arg is None for keyword in node.keywords):  # dict(**x)
            return node
        children = [keyword.value for keyword in node.keywords]
    else:
        return node
    return next((refused for refused in map(_first_refused, children) if refused is not None), None)


def refused_part(text: str) -> str | None:
    """The first part of the Python expression ``text`` outside ``GRAMMAR`` (all of it where it does not parse), or
    None where rl-zoo3 may evaluate it: ``refused_part("dict(a=__import__('os'))") == "__import__('os')"``."""
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return text
    refused = _first_refused(tree.body)
    return None if refused is None else (ast.get_source_segment(text, refused) or ast.dump(refused))


def refused_import(key: str, value: Any) -> str | None:
    """The first name in ``value`` (a setting of ``IMPORTED``: a name, a ``{name: kwargs}``, or a list of them) that
    is not a subclass of the key's base class in ``TRUSTED_PACKAGES``, or None."""
    for item in value if isinstance(value, list) else [value]:
        name = next(iter(item)) if isinstance(item, dict) and len(item) == 1 else item
        if item is None or (key == "policy" and isinstance(name, str) and "." not in name):  # none, or an alias
            continue
        module, _, attribute = name.rpartition(".") if isinstance(name, str) else ("", "", "")
        if module.split(".")[0] not in TRUSTED_PACKAGES:
            return repr(name)
        try:
            found = getattr(importlib.import_module(module), attribute)
        except (ImportError, AttributeError):
            return repr(name)
        if not (isinstance(found, type) and issubclass(found, IMPORTED[key])):
            return repr(name)
    return None


def check_settings(path: Path | str, entry: str | None, settings: Mapping[str, Any]) -> None:
    """Raise a ValueError naming the file, the entry, the key and the text of the first setting rl-zoo3 would
    evaluate (``EVALUATED``) outside ``GRAMMAR``, or import (``IMPORTED``) from outside ``TRUSTED_PACKAGES``."""
    where = f"{path} [{entry}]" if entry is not None else str(path)
    for key in EVALUATED:
        text = settings.get(key)
        part = refused_part(text) if isinstance(text, str) else None
        if part is not None:
            raise ValueError(
                f"{where}: {key} {text!r} is refused: rl-zoo3 evaluates it as Python, and this package's zoo lets "
                f"through only {GRAMMAR} ({part!r} is none of these)"
            )
    for key, base in IMPORTED.items():
        name = refused_import(key, settings[key]) if key in settings else None
        if name is not None:
            raise ValueError(
                f"{where}: {key} {name} is refused: rl-zoo3 imports and calls it, and this package's zoo lets through "
                f"only {base.__name__} classes of {', '.join(TRUSTED_PACKAGES)}"
            )


class RunFileLoader(yaml.SafeLoader):
    """YAML's safe loader with the Python tags rl-zoo3 writes into a run's ``args.yml`` and ``config.yml``: the
    ``OrderedDict`` of the settings, tuples, and the classes of ``RUN_FILE_CLASSES``. Any other Python tag fails."""


def _refuse(node: yaml.Node) -> yaml.constructor.ConstructorError:
    return yaml.constructor.ConstructorError(None, None, f"refused the tag {node.tag!r} (it would run code)", node.start_mark)


def _ordered_dict(loader: RunFileLoader, suffix: str, node: yaml.Node) -> OrderedDict:
    if suffix != "collections.OrderedDict" or not isinstance(node, yaml.SequenceNode) or len(node.value) != 1:
        raise _refuse(node)
    (pairs,) = loader.construct_sequence(node, deep=True)
    if not (isinstance(pairs, list) and all(isinstance(pair, list) and len(pair) == 2 for pair in pairs)):
        raise _refuse(node)
    return OrderedDict((key, value) for key, value in pairs)


def _class(loader: RunFileLoader, suffix: str, node: yaml.Node) -> type:
    if suffix not in RUN_FILE_CLASSES:
        raise _refuse(node)
    return RUN_FILE_CLASSES[suffix]


RunFileLoader.add_multi_constructor("tag:yaml.org,2002:python/object/apply:", _ordered_dict)
RunFileLoader.add_multi_constructor("tag:yaml.org,2002:python/name:", _class)
RunFileLoader.add_constructor(
    "tag:yaml.org,2002:python/tuple", lambda loader, node: tuple(loader.construct_sequence(node, deep=True))
)


def load_yml(path: Path, loader: type[yaml.SafeLoader] = yaml.SafeLoader) -> Any:
    """The contents of the yml file ``path`` read by ``loader``; a ValueError naming the file where it fails."""
    try:
        return yaml.load(path.read_text(), Loader=loader)  # a safe loader
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f"{path}: cannot read it ({error})") from None


def check_run_folder(folder: Path) -> None:
    """Check a run's ``args.yml`` and ``config.yml`` in ``folder`` (those present) before rl-zoo3 reads them: each
    loads by ``RunFileLoader``, and ``config.yml``'s settings pass ``check_settings``; a ValueError otherwise."""
    for name in ("args.yml", "config.yml"):
        path = folder / name
        if path.is_file():
            contents = load_yml(path, RunFileLoader)
            if name == "config.yml" and isinstance(contents, Mapping):
                check_settings(path, None, contents)


_unchecked_get_model_path: Callable[..., tuple[str, str, str]] | None = None


def guard_run_files() -> None:
    """Make rl-zoo3's ``get_model_path``, by which ``enjoy`` and ``record_video`` find a run, check that run's files
    (``check_run_folder``) before they read them, exiting with the reason where a file fails."""
    global _unchecked_get_model_path
    import rl_zoo3.utils

    if _unchecked_get_model_path is not None:
        return
    unchecked = _unchecked_get_model_path = rl_zoo3.utils.get_model_path

    @functools.wraps(unchecked)
    def get_model_path(exp_id: int, folder: str, algo: str, env_name: Any, *args: Any, **kwargs: Any) -> tuple[str, str, str]:
        found = unchecked(exp_id, folder, algo, env_name, *args, **kwargs)
        try:
            check_run_folder(Path(found[2]) / str(env_name))
        except ValueError as error:
            raise SystemExit(str(error)) from None
        return found

    rl_zoo3.utils.get_model_path = get_model_path
    if "rl_zoo3.enjoy" in sys.modules:  # it imported the unchecked one by name
        setattr(sys.modules["rl_zoo3.enjoy"], "get_model_path", get_model_path)  # noqa: B010
