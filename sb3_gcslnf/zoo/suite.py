"""The standard goal-conditioned tasks of gymnasium-robotics in the zoo: the ids the package's rl-zoo3 files have
entries for beside the package's own envs, registered when a command names one, and the two algorithms the zoo
trains on them that are no column of the paper's tables (SAC + HER, rewarded by the env or by p_phi).

gymnasium-robotics registers its envs when it is imported; rl-zoo3 imports only what ``--gym-packages`` names, so
``python -m sb3_gcslnf.zoo`` imports it itself when ``--env`` names an id Gymnasium does not know yet
(``register_env``). The envs are built from their registered spec, in subprocess workers too. ``record_video``
renders MuJoCo's frames off screen, through EGL where no display is set (``use_headless_opengl``).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys

import gymnasium as gym
from stable_baselines3 import SAC
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_gcslnf.her.learned_reward_models import LearnedRewardSAC

#: gymnasium-robotics' goal envs with an entry in the package's rl-zoo3 files (gymnasium-robotics 1.4, MuJoCo 3):
#: the four Fetch tasks (T = 50), two point mazes (T = 300, 600) and the ant maze (T = 700)
ROBOTICS_SUITE: tuple[str, ...] = (
    "FetchReach-v4",
    "FetchPush-v4",
    "FetchSlide-v4",
    "FetchPickAndPlace-v4",
    "PointMaze_UMaze-v3",
    "PointMaze_Medium-v3",
    "AntMaze_UMaze-v5",
)

#: algorithms the zoo trains beside ``sb3_gcslnf.ALGORITHMS`` (their files ``hyperparams/<name>.yml`` cover
#: ``ROBOTICS_SUITE``): SB3's SAC + ``HerReplayBuffer`` (``her_sac``) and SAC + ``LearnedRewardHerReplayBuffer``
#: (``her_sac_learned``, rewarded by p_phi). The zoo builds both as ``LearnedRewardSAC``: SB3's SAC with its inputs
#: checked, which also saves p_phi where the buffer learns it. They are no entry of ``ALGORITHMS``, whose entries are
#: the columns of the reproduction's tables.
ZOO_ALGORITHMS: dict[str, type[BaseAlgorithm]] = {"her_sac": SAC, "her_sac_learned": LearnedRewardSAC}

#: the algorithms whose rl-zoo3 files have an entry for every env of ``ROBOTICS_SUITE``
SUITE_ALGORITHMS: tuple[str, ...] = ("gcslnf", "gcsl", "her_tqc", "her_sac", "her_sac_learned")

ROBOTICS_EXTRA = "pip install 'sb3-gcslnf[robotics]'"


def register_env(env_id: str | None) -> None:
    """Make ``env_id`` known to Gymnasium where gymnasium-robotics has it: import gymnasium-robotics (which registers
    its envs) unless the id is registered already; nothing for ``None``. An id Gymnasium knows nowhere is left to
    rl-zoo3, whose error suggests the closest registered one.

    :raises SystemExit: ``env_id`` is one of ``ROBOTICS_SUITE`` and gymnasium-robotics is not installed.
    """
    if env_id is None or env_id in gym.registry:
        return
    if importlib.util.find_spec("gymnasium_robotics") is None:
        if env_id in ROBOTICS_SUITE:
            raise SystemExit(f"--env {env_id} is a gymnasium-robotics env, which is not installed: {ROBOTICS_EXTRA}")
        return
    try:
        gym.register_envs(importlib.import_module("gymnasium_robotics"))
    except ImportError as error:  # installed, but it or MuJoCo fails to import
        raise SystemExit(f"--env {env_id}: gymnasium-robotics failed to import ({error}); {ROBOTICS_EXTRA}") from None


def use_headless_opengl() -> None:
    """MuJoCo's headless OpenGL, ``MUJOCO_GL=egl``, where no window can open (Linux without ``DISPLAY`` or
    ``WAYLAND_DISPLAY``) and ``MUJOCO_GL`` is unset: rl-zoo3's ``record_video`` asks gymnasium-robotics' tasks for
    ``rgb_array`` frames, which MuJoCo's default GLFW cannot draw without a display (the package's own Fetch envs
    do the same; EGL needs libEGL, e.g. ``apt install libegl1``). A ``MUJOCO_GL`` that is set is kept."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("MUJOCO_GL", "egl")
