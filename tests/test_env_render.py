"""render_mode="human" of the 2-D envs (a pygame window, headless through SDL's dummy driver) and headless Fetch rendering."""

import os
import subprocess
import sys
import textwrap

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gymnasium_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.vec_env import DummyVecEnv

import sb3_gcslnf  # noqa: F401  (registers the envs)
from sb3_gcslnf.envs import CORE_ENVIRONMENTS, PointMassEnv, fetch
from sb3_gcslnf.envs.window import Window

pygame = pytest.importorskip("pygame", reason="render_mode='human' needs pygame: pip install pygame")


@pytest.fixture
def headless(monkeypatch):
    """SDL draws into an invisible window; the test counts the frames each window shows."""
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    frames = []
    show = Window.show

    def counting_show(window, frame):
        frames.append(frame.copy())
        show(window, frame)

    monkeypatch.setattr(Window, "show", counting_show)
    return frames


def window_pixels(env: gym.Env) -> np.ndarray:
    """What the env's window shows, as an (H, W, 3) array."""
    return pygame.surfarray.array3d(env.unwrapped.window.screen).swapaxes(0, 1)


def run_both(env_id: str, steps: int = 3) -> tuple[gym.Env, gym.Env]:
    """A human-mode and an rgb_array env, seeded alike, after a reset and the same ``steps`` random actions."""
    human, rgb = gym.make(env_id, render_mode="human"), gym.make(env_id, render_mode="rgb_array")
    human.reset(seed=5)
    rgb.reset(seed=5)
    human.action_space.seed(5)
    for _ in range(steps):
        action = human.action_space.sample()
        human.step(action)
        rgb.step(action)
    return human, rgb


@pytest.mark.parametrize("env_id", CORE_ENVIRONMENTS)
def test_human_mode_shows_the_rgb_array_frame_after_reset_and_each_step(env_id, headless):
    human, rgb = run_both(env_id)
    assert len(headless) == 4  # reset and three steps, each one frame
    frame = rgb.render()
    assert np.array_equal(window_pixels(human), frame)
    assert human.render() is None
    assert len(headless) == 4  # the state on screen is not shown again
    human.close()
    assert human.unwrapped.window.screen is None and not pygame.display.get_init()
    rgb.close()


@pytest.mark.parametrize("env_id", ["sb3_gcslnf/PointMass-v0", "sb3_gcslnf/CarPointMass-v0"])  # discrete, continuous
def test_human_mode_envs_pass_the_checkers(env_id, headless):
    env = gym.make(env_id, render_mode="human").unwrapped  # SB3's checker needs compute_reward, which wrappers hide
    gymnasium_check_env(env, skip_render_check=False)
    sb3_check_env(env, skip_render_check=False)
    assert gym.make("sb3_gcslnf/PointMass-v0").metadata["render_modes"] == ["human", "rgb_array"]


def test_vec_env_render_after_each_step_shows_each_state_once(headless):
    vec_env = DummyVecEnv([lambda: gym.make("sb3_gcslnf/FourRoom-v0", render_mode="human")])
    vec_env.seed(0)
    vec_env.reset()
    for _ in range(3):
        vec_env.step(np.array([vec_env.action_space.sample()]))
        assert vec_env.render("human") is None  # what rl-zoo3's enjoy calls after each step
    assert len(headless) == 4
    vec_env.close()
    assert not pygame.display.get_init()


def test_an_override_calling_super_step_shows_one_frame(headless):
    class StepCountingPointMass(PointMassEnv):
        def step(self, action):
            self.steps = getattr(self, "steps", 0) + 1
            return super().step(action)

    env = StepCountingPointMass(render_mode="human")
    env.reset(seed=0)
    env.step(0)
    assert len(headless) == 2 and env.steps == 1
    env.close()


def test_a_missing_pygame_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)
    with pytest.raises(ImportError, match="pip install pygame"):
        gym.make("sb3_gcslnf/PointMass-v0", render_mode="human")
    assert gym.make("sb3_gcslnf/PointMass-v0", render_mode="rgb_array").reset(seed=0)


def no_display(monkeypatch):
    """A Linux machine without X11 or Wayland display and without ``MUJOCO_GL``."""
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(sys, "platform", "linux")


def test_fetch_picks_egl_without_a_display_and_keeps_a_chosen_backend(monkeypatch):
    no_display(monkeypatch)
    fetch._configure_opengl("FetchReach-v4", None)
    assert "MUJOCO_GL" not in os.environ
    fetch._configure_opengl("FetchReach-v4", "rgb_array")
    assert os.environ["MUJOCO_GL"] == "egl"
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    fetch._configure_opengl("FetchReach-v4", "rgb_array")
    assert os.environ["MUJOCO_GL"] == "osmesa"
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.delenv("MUJOCO_GL")
    fetch._configure_opengl("FetchReach-v4", "rgb_array")
    assert "MUJOCO_GL" not in os.environ


def test_human_fetch_without_a_display_says_what_it_needs(monkeypatch):
    no_display(monkeypatch)
    with pytest.raises(RuntimeError, match="needs a display"):
        fetch.make_fetch_reach(render_mode="human")


def test_fetch_renders_rgb_arrays_headless_in_a_fresh_process():
    pytest.importorskip("gymnasium_robotics", reason="the Fetch envs need the `robotics` extra")
    code = textwrap.dedent(
        """
        import gymnasium as gym
        import sb3_gcslnf
        env = gym.make("sb3_gcslnf/FetchPush-v0", render_mode="rgb_array")
        env.reset(seed=0)
        frame = env.render()
        print(frame.shape, frame.dtype, frame.std() > 0)
        """
    )
    environment = {key: value for key, value in os.environ.items() if key not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}
    result = subprocess.run([sys.executable, "-c", code], env=environment, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == "(480, 480, 3) uint8 True"
