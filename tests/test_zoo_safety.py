"""The zoo reads the files it is given without running them: every spelling of rl-zoo3's ``--conf-file`` trains with
the user's file, and a hyperparameter file, or a run folder's ``args.yml`` or ``config.yml``, whose strings rl-zoo3
would evaluate (or whose Python tags it would construct) is refused before rl-zoo3 reads it."""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path
from unittest import mock

import pytest
import yaml

from sb3_gcslnf import GCSLNF
from sb3_gcslnf.zoo.launcher import HYPERPARAMS, register_with_zoo, zoo_arguments

ROOT = Path(__file__).parents[1]
ENV = "sb3_gcslnf/PointMass-v0"
RUN = "sb3_gcslnf-PointMass-v0"
SETTINGS = {"n_timesteps": 100, "policy": "MultiInputPolicy", "batch_size": 16, "policy_kwargs": "dict(net_arch=[16])",
            "distance_kwargs": {"net_arch": [16]}}  # fmt: skip
ATTACK = "__import__('os').system('touch PWNED')"


def zoo(*arguments: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sb3_gcslnf.zoo", *arguments], cwd=cwd, capture_output=True, text=True,
                          timeout=300)  # fmt: skip


def write(path: Path, settings: dict) -> Path:
    path.write_text(yaml.safe_dump({ENV: settings}))
    return path


@pytest.fixture(scope="module")
def train_parser() -> argparse.ArgumentParser:
    """rl-zoo3's own ``train`` parser, caught as ``train()`` builds it."""
    register_with_zoo()
    import rl_zoo3.train

    caught = []

    def catch(parser, *args, **kwargs):
        caught.append(parser)
        raise SystemExit

    with mock.patch.object(argparse.ArgumentParser, "parse_args", catch), pytest.raises(SystemExit):
        rl_zoo3.train.train()
    return caught[0]


def spellings(value: str) -> list[list[str]]:
    """Every prefix of ``--conf-file`` and of ``-conf``, with its value apart or after an ``=``."""
    names = [*("--conf-file"[:end] for end in range(3, 12)), *("-conf"[:end] for end in range(2, 6))]
    return [[name, value] for name in names] + [[f"{name}={value}"] for name in names]


def test_every_spelling_rl_zoo3_takes_for_its_conf_file_trains_with_the_users_file(train_parser, tmp_path):
    mine = str(write(tmp_path / "mine.yml", SETTINGS))
    taken = 0
    for spelling in spellings(mine):
        arguments = ["--algo", "gcslnf", "--env", ENV, *spelling]
        given, _ = train_parser.parse_known_args(arguments)
        if given.conf_file != mine:
            continue  # argparse does not take it (-con=x): rl-zoo3 refuses it
        taken += 1
        parsed, _ = train_parser.parse_known_args(zoo_arguments("train", arguments))
        assert parsed.conf_file == mine, spelling  # not the package's file appended after it
    assert taken == 23  # the 9 prefixes of --conf-file, apart and with =; the 4 of -conf apart, and -conf=
    parsed, _ = train_parser.parse_known_args(zoo_arguments("train", ["--algo", "gcslnf", "--env", ENV]))
    assert parsed.conf_file == str(HYPERPARAMS / "gcslnf.yml")  # none given: the package's


def test_training_with_conf_uses_the_users_file_and_args_yml_records_it(tmp_path):
    mine = write(tmp_path / "mine.yml", SETTINGS)
    done = zoo("train", "--algo", "gcslnf", "--env", ENV, "--conf", str(mine), "-f", str(tmp_path), "--eval-freq", "-1",
               "--seed", "0", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    run = tmp_path / "gcslnf" / f"{RUN}_1"
    assert f"- - conf_file\n    - {mine}\n" in (run / RUN / "args.yml").read_text()  # rl-zoo3's record of its arguments
    model = GCSLNF.load(run / f"{RUN}.zip")
    assert model.num_timesteps == 100 and model.batch_size == 16 and model.policy.net_arch == [16]


@pytest.mark.parametrize(
    ("key", "value"),
    [("policy_kwargs", f"dict(net_arch=[16], x={ATTACK})"), ("replay_buffer_kwargs", ATTACK), ("monitor_kwargs", ATTACK),
     ("normalize", f"dict(norm_obs={ATTACK})"), ("replay_buffer_class", "open"), ("policy_kwargs", "dict(**globals())")],
)  # fmt: skip
def test_a_string_rl_zoo3_would_evaluate_outside_the_grammar_is_refused_naming_file_key_and_text(key, value, tmp_path):
    bad = write(tmp_path / "bad.yml", {**SETTINGS, key: value})
    with pytest.raises(SystemExit, match=rf"bad\.yml \[sb3_gcslnf/PointMass-v0\]: {key} .* is refused: rl-zoo3 evaluates"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", ENV, "-conf", str(bad)])


@pytest.mark.parametrize(
    ("key", "value"),
    [("callback", [{"subprocess.Popen": {"args": "touch PWNED", "shell": True}}]), ("env_wrapper", "os.system"),
     ("callback", "stable_baselines3.common.save_util.load_from_pkl"), ("vec_env_wrapper", "gymnasium.Wrapper"),
     ("policy", "builtins.exec")],
)  # fmt: skip
def test_a_class_rl_zoo3_would_import_and_call_from_elsewhere_is_refused(key, value, tmp_path):
    bad = write(tmp_path / "bad.yml", {**SETTINGS, key: value})
    with pytest.raises(SystemExit, match=rf"bad\.yml \[sb3_gcslnf/PointMass-v0\]: {key} .* is refused: rl-zoo3 imports"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", ENV, "-conf", str(bad)])


def test_python_tags_and_python_files_are_refused_and_the_packages_files_pass(tmp_path):
    tagged = tmp_path / "tagged.yml"
    tagged.write_text(f'{ENV}:\n  n_timesteps: 100\n  seed: !!python/object/apply:os.system ["touch PWNED"]\n')
    with pytest.raises(SystemExit, match=r"(?s)tagged\.yml: cannot read it .*python/object/apply:os\.system"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", ENV, "-conf", str(tagged)])
    script = tmp_path / "conf.py"
    script.write_text(f"x: {{'{ENV}': 1}}\n")  # yml and Python at once: rl-zoo3 would exec it
    with pytest.raises(SystemExit, match=r"conf\.py: this package's zoo reads \.yml or \.yaml files only"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", ENV, "-conf", str(script)])
    for config in sorted(HYPERPARAMS.glob("*.yml")):
        for env_id in yaml.safe_load(config.read_text()):
            zoo_arguments("train", ["--algo", config.stem, "--env", env_id])
    assert not (tmp_path / "PWNED").exists()


def crafted_copy(tmp_path: Path, file: str, old: str, new: str) -> Path:
    """A copy of the pretrained point-mass run whose ``file`` has ``old`` replaced by ``new``; its log folder."""
    folder = tmp_path / "pretrained"
    shutil.copytree(ROOT / "pretrained" / "gcslnf" / f"{RUN}_1", folder / "gcslnf" / f"{RUN}_1")
    path = folder / "gcslnf" / f"{RUN}_1" / RUN / file
    assert old in path.read_text()
    path.write_text(path.read_text().replace(old, new))
    return folder


@pytest.mark.parametrize(
    ("file", "old", "new"),
    [("args.yml", "- - env_kwargs\n    - null", '- - env_kwargs\n    - !!python/object/apply:os.system ["touch PWNED"]'),
     ("config.yml", "- - gamma", f'- - normalize\n    - "{ATTACK}"\n  - - gamma')],
)  # fmt: skip
def test_enjoy_refuses_a_crafted_copy_of_a_pretrained_folder_before_rl_zoo3_reads_it(file, old, new, tmp_path):
    folder = crafted_copy(tmp_path, file, old, new)
    done = zoo("enjoy", "--algo", "gcslnf", "--env", ENV, "-f", str(folder), "--no-render", "-n", "10", cwd=tmp_path)
    assert done.returncode != 0 and not (tmp_path / "PWNED").exists()
    assert f"{RUN}/{file}" in done.stderr and ("refused the tag" in done.stderr or "is refused" in done.stderr)


def test_enjoy_plays_the_pretrained_agent_and_a_run_trained_with_an_activation_override(tmp_path):
    done = zoo("enjoy", "--algo", "gcslnf", "--env", ENV, "-f", str(ROOT / "pretrained"), "--no-render", "-n", "100",
               cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0 and "Success rate" in done.stdout, done.stderr[-2000:]
    from sb3_gcslnf.zoo.safe_files import check_run_folder

    def named_class(name: str) -> str:  # a config.yml setting as rl-zoo3 writes a class given by -params
        return f"- - activation\n    - !!python/name:{name} ''\n  - - gamma"

    folder = crafted_copy(tmp_path, "config.yml", "- - gamma", named_class("torch.nn.modules.activation.ReLU"))
    check_run_folder(folder / "gcslnf" / f"{RUN}_1" / RUN)  # let through
    crafted = crafted_copy(tmp_path / "other", "config.yml", "- - gamma", named_class("os.system"))
    with pytest.raises(ValueError, match=r"config\.yml: cannot read it .*refused the tag '.*python/name:os\.system'"):
        check_run_folder(crafted / "gcslnf" / f"{RUN}_1" / RUN)
