"""Registers the package with rl-zoo3 and runs rl-zoo3's train, enjoy, record_video or hyperparameter search, or
plots the runs' curves by final distance. gymnasium-robotics' ids (FetchReach-v4, PointMaze_UMaze-v3, ...) need no
--gym-packages: the launcher imports gymnasium-robotics when --env names an id Gymnasium does not know."""

from __future__ import annotations

import runpy
import sys
from collections.abc import Sequence
from pathlib import Path

from stable_baselines3.common.base_class import BaseAlgorithm

import sb3_gcslnf  # noqa: F401  # registers the envs, here and in subprocess workers that import this module
from sb3_gcslnf.algorithms import ALGORITHMS
from sb3_gcslnf.common.hyperparameters import ENTROPY_TUNED_RULES, RULES, Rule, check_hyperparameters
from sb3_gcslnf.common.torch_settings import configure_torch_for_small_networks
from sb3_gcslnf.extras import require
from sb3_gcslnf.her import LearnedRewardHerReplayBuffer
from sb3_gcslnf.her.learned_reward_models import SAVING_P_PHI
from sb3_gcslnf.zoo.safe_files import check_settings, guard_run_files, load_yml
from sb3_gcslnf.zoo.suite import ZOO_ALGORITHMS, register_env, use_headless_opengl

COMMANDS = ("train", "enjoy", "record_video", "optimize", "plot")
HYPERPARAMS = Path(__file__).with_name("hyperparams")  # the package's rl-zoo3 files (shipped inside it)
USAGE = f"usage: python -m sb3_gcslnf.zoo {{{','.join(COMMANDS)}}} [rl-zoo3 arguments, e.g. --algo gcslnf --env ID]"


def zoo_algorithms() -> dict[str, type[BaseAlgorithm]]:
    """Every algorithm the zoo trains, by ``--algo`` name: the registered ones (``ALGORITHMS``), then the zoo's own
    (``ZOO_ALGORITHMS``: SAC + HER on gymnasium-robotics), each by the class ``register_with_zoo`` gives rl-zoo3."""
    classes = {name: entry.model_class for name, entry in ALGORITHMS.items()} | ZOO_ALGORITHMS
    return {name: SAVING_P_PHI.get(model_class, model_class) for name, model_class in classes.items()}


def register_with_zoo() -> None:
    """Add every algorithm of ``zoo_algorithms``, its Optuna sampler and converter, the final-distance evaluations
    (the best model and the search's objective) and the learned-reward replay buffer to rl-zoo3 (its modules share
    one ``ALGOS`` dict, so adding to it reaches them all)."""
    import rl_zoo3.exp_manager
    import rl_zoo3.hyperparams_opt
    import rl_zoo3.utils

    from sb3_gcslnf.zoo.objective import FinalDistanceEvalCallback, FinalDistanceTrialEvalCallback
    from sb3_gcslnf.zoo.samplers import sampler_and_converter

    for name, model_class in zoo_algorithms().items():  # SB3's off-policy classes as those that save p_phi
        rl_zoo3.utils.ALGOS[name] = model_class
        sampler, converter = sampler_and_converter(name)
        rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER[name] = sampler
        rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER[name] = converter
    # a zoo file's replay_buffer_class is evaluated in exp_manager's namespace
    rl_zoo3.exp_manager.LearnedRewardHerReplayBuffer = LearnedRewardHerReplayBuffer  # type: ignore[attr-defined]
    rl_zoo3.exp_manager.TrialEvalCallback = FinalDistanceTrialEvalCallback  # type: ignore[misc]
    rl_zoo3.exp_manager.EvalCallback = FinalDistanceEvalCallback  # type: ignore[misc]


def _option(arguments: Sequence[str], long: str, short: str | None = None) -> str | None:
    """The value rl-zoo3's argparse takes for the option ``long`` (``--conf-file``) or its single-dash ``short``
    (``-conf``), spelled as argparse accepts them: ``--conf-file x``, ``--conf-file=x`` and any prefix of ``long``
    (``--conf x``, ``--conf=x``: argparse takes unambiguous prefixes, and refuses ambiguous ones itself), ``-conf x``,
    ``-conf=x`` and a prefix of ``short`` followed by its value (``-con x``). The last one given counts, as in
    argparse; nothing after ``--``."""
    value, index = None, 0
    while index < len(arguments) and arguments[index] != "--":
        name, equals, attached = arguments[index].partition("=")
        is_long = name.startswith("--") and len(name) > 2 and long.startswith(name)
        is_short = bool(short) and len(name) > 1 and not name.startswith("--")
        is_short = is_short and (name == short if equals else str(short).startswith(name))
        if (is_long or is_short) and (equals or index + 1 < len(arguments)):
            value = attached if equals else arguments[index + 1]
            index += 0 if equals else 1
        index += 1
    return value


def check_algorithm(algo: str | None) -> None:
    """Refuse an ``--algo`` that neither this package nor rl-zoo3 has, listing both."""
    import rl_zoo3.utils

    ours = zoo_algorithms()
    if algo is not None and algo not in ours and algo not in rl_zoo3.utils.ALGOS:
        theirs = sorted(set(rl_zoo3.utils.ALGOS) - set(ours))
        raise SystemExit(f"unknown --algo {algo}: this package has {', '.join(ours)}; rl-zoo3 has {', '.join(theirs)}")


def _rules(algo: str | None) -> dict[str, Rule]:
    """The argument rules of ``algo``'s class: SAC's and TQC's ``ent_coef`` may be "auto"."""
    import rl_zoo3.utils
    from sb3_contrib import TQC
    from stable_baselines3 import SAC

    model_class = zoo_algorithms().get(algo or "", rl_zoo3.utils.ALGOS.get(algo or ""))
    return ENTROPY_TUNED_RULES if isinstance(model_class, type) and issubclass(model_class, (SAC, TQC)) else RULES


def check_zoo_file(config: Path, env_id: str | None, rules: dict[str, Rule] = RULES) -> None:
    """Refuse an rl-zoo3 file that is no yml file (rl-zoo3 runs a ``.py`` file), holds no settings, has a setting
    rl-zoo3 would evaluate or import outside the safe grammar (``check_settings``, every entry), no entry for
    ``env_id``, or whose entry (and its ``env_kwargs``) breaks the constructors' ``rules``, before rl-zoo3 reads it."""
    if config.suffix not in (".yml", ".yaml"):
        raise SystemExit(f"-conf {config}: this package's zoo reads .yml or .yaml files only (rl-zoo3 runs a .py one)")
    try:
        settings = load_yml(config)
        for entry, values in settings.items() if isinstance(settings, dict) else ():
            if isinstance(values, dict):
                check_settings(config, str(entry), values)
    except ValueError as error:
        raise SystemExit(f"-conf {error}") from None
    if not isinstance(settings, dict) or not settings:
        raise SystemExit(f"-conf {config} holds no settings: it must map env ids to their hyperparameters")
    if env_id is None:
        return
    if env_id not in settings:
        raise SystemExit(f"-conf {config} has no entry for --env {env_id}; its entries: {', '.join(map(str, settings))}")
    if not isinstance(settings[env_id], dict):
        raise SystemExit(f"-conf {config}: the entry for {env_id} must map hyperparameter names to values")
    env_kwargs = settings[env_id].get("env_kwargs") or {}
    try:
        check_hyperparameters(f"{config.name} [{env_id}]", settings[env_id], rules=rules)
        if not isinstance(env_kwargs, dict):
            raise ValueError(f"{config.name} [{env_id}]: env_kwargs must be a mapping, got {env_kwargs!r}")
        check_hyperparameters(f"{config.name} [{env_id}] env_kwargs", env_kwargs)
    except ValueError as error:
        raise SystemExit(str(error)) from None


def zoo_arguments(command: str, arguments: Sequence[str]) -> list[str]:
    """rl-zoo3's arguments for ``command``: ``optimize`` is ``train -optimize``, and training reads
    the package's ``sb3_gcslnf/zoo/hyperparams/<algo>.yml`` unless ``-conf`` (``--conf-file``, ``--conf``, ...) names
    another file; the file is checked first (``check_zoo_file``)."""
    arguments = list(arguments)
    if command in ("train", "optimize"):
        algo = _option(arguments, "--algo")
        check_algorithm(algo)
        given = _option(arguments, "--conf-file", "-conf")
        if given is None and algo is not None:
            config = HYPERPARAMS / f"{algo}.yml"
            if not config.exists():
                raise SystemExit(f"no rl-zoo3 file of this package for --algo {algo} at {config}: pass -conf <file.yml>")
            arguments += ["-conf", str(config)]
        if given is not None or algo is not None:
            check_zoo_file(Path(given) if given is not None else config, _option(arguments, "--env"), _rules(algo))
    if command == "optimize" and "-optimize" not in arguments and "--optimize-hyperparameters" not in arguments:
        arguments.append("-optimize")
    return arguments


def main(argv: Sequence[str] | None = None) -> None:
    """Run rl-zoo3's ``command`` with the package registered: ``main(["train", "--algo", "gcslnf", ...])``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] in (["-h"], ["--help"]):
        print(f"{USAGE}\n\n{__doc__}\n`python -m sb3_gcslnf.zoo train --help` shows rl-zoo3's own arguments.")
        return
    if not argv or argv[0] not in COMMANDS:
        raise SystemExit(USAGE)
    command = argv[0]
    if command == "plot":  # by final distance, from the runs' evaluations.npz
        from sb3_gcslnf.zoo.plots import main as plot

        plot(argv[1:])
        return
    require("rl_zoo3", "zoo")
    configure_torch_for_small_networks(1)  # one thread per run; rl-zoo3's --num-threads overrides it
    register_with_zoo()
    if command == "record_video":
        use_headless_opengl()  # MuJoCo's frames without a display, before gymnasium-robotics imports MuJoCo
    register_env(_option(argv[1:], "--env"))  # gymnasium-robotics' ids, which rl-zoo3 does not import
    if command in ("enjoy", "record_video"):
        guard_run_files()  # a run's args.yml and config.yml checked before rl-zoo3 reads them with its unsafe loader
    sys.argv = [f"sb3_gcslnf.zoo {command}", *zoo_arguments(command, argv[1:])]
    if command in ("train", "optimize"):
        from rl_zoo3.train import train

        train()
    elif command == "enjoy":
        from sb3_gcslnf.zoo.enjoy_summary import enjoy_with_summary

        enjoy_with_summary()  # rl-zoo3's enjoy, then the episodes' mean final distance and success rate
    else:  # rl-zoo3's record_video is a script without a main(); the envs are registered above
        runpy.run_module("rl_zoo3.record_video", run_name="__main__", alter_sys=True)
