"""SB3 conventions that every registered algorithm keeps, on Discrete and (where supported) Box actions:
save/load with and without env, the replay buffer round trip, seeding, ``set_env``, ``SubprocVecEnv``,
``EvalCallback`` and the shapes of ``predict``."""

from __future__ import annotations

import functools

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import SubprocVecEnv

from sb3_gcslnf import ALGORITHMS, EpisodeReplayBuffer
from tests.algorithm_checks import CASES, POINT_MASS, make_env, observations, parameters, small_model

STEPS = 250  # enough for the first gradient steps of every algorithm (HER and the warm-ups start after 2 episodes)
case_ids = [f"{name}-{kind}" for name, kind in CASES]
cases = pytest.mark.parametrize("name, kind", CASES, ids=case_ids)


@functools.cache
def trained(name: str, kind: str):
    model = small_model(name, kind).learn(STEPS)
    assert model._n_updates > 0
    return model


def assert_same_state(first, second) -> None:
    """Networks and optimizer states (Adam moments) equal, tensor by tensor."""
    for a, b in zip(parameters(first), parameters(second), strict=True):
        np.testing.assert_array_equal(a, b)
    first_state, second_state = first.get_parameters(), second.get_parameters()
    assert first_state.keys() == second_state.keys()
    for key, saved in first_state.items():
        if "state" in saved:  # an optimizer
            restored = second_state[key]
            assert saved["state"].keys() == restored["state"].keys() and len(saved["state"]) > 0, key
            for index, moments in saved["state"].items():
                th.testing.assert_close(moments["exp_avg"], restored["state"][index]["exp_avg"])


@cases
@pytest.mark.parametrize("with_env", [True, False], ids=["with_env", "without_env"])
def test_save_load_round_trip(name, kind, with_env, tmp_path):
    model = trained(name, kind)
    model.save(tmp_path / "model")
    model.save_replay_buffer(tmp_path / "buffer")
    model_class = ALGORITHMS[name].model_class
    if not with_env and not isinstance(model.replay_buffer, EpisodeReplayBuffer):
        with pytest.raises(AssertionError, match="HerReplayBuffer"):  # SB3's own limitation, kept by its HER baselines
            model_class.load(tmp_path / "model")
        return
    loaded = model_class.load(tmp_path / "model", env=make_env(name, kind) if with_env else None)
    assert type(loaded.policy) is type(model.policy)
    assert_same_state(model, loaded)
    obs = observations()
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert loaded.learning_starts == model.learning_starts and loaded.batch_size == model.batch_size
    if with_env:  # training goes on from the saved model and buffer
        loaded.load_replay_buffer(tmp_path / "buffer")
        loaded.learn(60, reset_num_timesteps=False)
        assert loaded._n_updates > model._n_updates


@cases
def test_replay_buffer_round_trip(name, kind, tmp_path):
    model = trained(name, kind)
    model.save_replay_buffer(tmp_path / "buffer")
    other = small_model(name, kind, seed=1)
    other.load_replay_buffer(tmp_path / "buffer")
    saved, loaded = model.replay_buffer, other.replay_buffer
    for key in saved.observations:
        np.testing.assert_array_equal(saved.observations[key], loaded.observations[key])
        np.testing.assert_array_equal(saved.next_observations[key], loaded.next_observations[key])
    np.testing.assert_array_equal(saved.actions, loaded.actions)
    assert (saved.pos, saved.full) == (loaded.pos, loaded.full)
    if isinstance(saved, EpisodeReplayBuffer):
        np.testing.assert_array_equal(saved.episode_length, loaded.episode_length)
        assert saved.n_finished_episodes == loaded.n_finished_episodes > 0
        first, second = (buffer for buffer in (saved, loaded))
        np.random.seed(7)
        expected = first.sample_original(64)
        np.random.seed(7)
        for a, b in zip(expected, second.sample_original(64), strict=True):
            th.testing.assert_close(a, b)


@cases
def test_same_seed_gives_identical_parameters(name, kind):
    first, second, other = (small_model(name, kind, seed=seed).learn(150) for seed in (3, 3, 4))
    assert_same_state(first, second)
    assert any(not np.array_equal(a, b) for a, b in zip(parameters(first), parameters(other), strict=True))


@cases
def test_set_env_and_continue_training(name, kind):
    model = small_model(name, kind).learn(120)
    updates = model._n_updates
    model.set_env(make_env(name, kind))
    model.learn(128, reset_num_timesteps=False)  # multiples of every train_freq (GCSL-NF's 4)
    assert model.num_timesteps == 248 and model._n_updates > updates


@cases
def test_subprocess_vec_env_trains_every_column(name, kind):
    if kind == "discrete":  # "module:id" makes worker processes import the package that registers the env
        env = make_vec_env(
            f"sb3_gcslnf:{POINT_MASS}", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv, env_kwargs=ALGORITHMS[name].env_kwargs
        )
    else:
        env = make_vec_env(lambda: make_env(name, kind), n_envs=2, seed=0, vec_env_cls=SubprocVecEnv)
    try:
        model = small_model(name, kind, env=env).learn(2 * 2 * 50 + 2 * 10)
        assert model._n_updates > 0 and model.num_timesteps >= 220
    finally:
        env.close()


@cases
def test_eval_callback_and_progress_bar(name, kind, tmp_path):
    callback = EvalCallback(Monitor(make_env(name, kind)), eval_freq=100, n_eval_episodes=2, log_path=str(tmp_path))
    small_model(name, kind).learn(200, callback=callback, progress_bar=True)
    assert callback.evaluations_timesteps == [100, 200]
    assert np.load(tmp_path / "evaluations.npz")["results"].shape == (2, 2)


@cases
def test_predict_shapes_and_bounds(name, kind):
    model = trained(name, kind)
    batch = observations(16)
    single = {key: value[0] for key, value in batch.items()}
    if kind == "discrete":
        assert model.predict(single, deterministic=True)[0].shape == ()
        actions = model.predict(batch, deterministic=True)[0]
        assert actions.shape == (16,) and np.all((actions >= 0) & (actions < 5))
    else:
        assert model.predict(single, deterministic=True)[0].shape == (2,)
        actions = model.predict(batch, deterministic=True)[0]
        assert actions.shape == (16, 2) and np.all(np.abs(actions) <= 2.0)
        assert np.abs(model.replay_buffer.actions).max() <= 1.0  # stored scaled to [-1, 1], as SB3 does
