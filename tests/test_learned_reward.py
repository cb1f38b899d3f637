"""p_phi as the reward of SB3's HER (``LearnedRewardHerReplayBuffer``): the rewards are p_phi's, the pairs come
from finished episodes only and follow eq. 6-8, and p_phi is saved with the model and with the buffer."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_gcslnf.her import (
    REWARD_FORMS,
    LearnedRewardDQN,
    LearnedRewardHerReplayBuffer,
    LearnedRewardSAC,
    LearnedRewardTQC,
    make_her_dqn_learned_reward,
)
from tests.algorithm_checks import POINT_MASS

SMALL_DISTANCE = dict(distance_kwargs=dict(net_arch=[16], threshold=2))


def empty_buffer(n_envs: int = 1, **kwargs) -> LearnedRewardHerReplayBuffer:
    env = DummyVecEnv([lambda: gym.make(POINT_MASS)] * n_envs)
    buffer = LearnedRewardHerReplayBuffer(500, env.observation_space, env.action_space, env, n_envs=n_envs, **kwargs)
    return buffer


def goal(episode: int, state: int) -> np.ndarray:
    """The achieved goal of state ``state`` of episode ``episode``: both numbers, readable back from any pair."""
    return np.array([[episode, state]], dtype=np.float32)


def add_episode(buffer: LearnedRewardHerReplayBuffer, episode: int, length: int, finished: bool = True) -> None:
    """An episode whose state i achieves goal(episode, i) and whose desired goal is goal(episode, 100)."""
    for t in range(length):
        observation = {"observation": goal(episode, t), "achieved_goal": goal(episode, t), "desired_goal": goal(episode, 100)}
        following = {"observation": goal(episode, t + 1), "achieved_goal": goal(episode, t + 1),
                     "desired_goal": goal(episode, 100)}  # fmt: skip
        done = np.array([finished and t == length - 1])
        buffer.add(observation, following, np.zeros((1, 1)), np.full(1, 7.0), done, [{}])


def test_rewards_are_p_phis_output_on_hand_made_pairs():
    buffer = empty_buffer(**SMALL_DISTANCE)
    for episode in range(3):
        add_episode(buffer, episode, 10)
    achieved = np.array([[0, 1], [2, 9], [1, 5]], dtype=np.float32)
    desired = np.array([[0, 2], [0, 0], [1, 5]], dtype=np.float32)
    with th.no_grad():
        proximity = buffer.distance.proximity(th.as_tensor(achieved), th.as_tensor(desired))
    rewards = buffer.learned_rewards(achieved, desired, None)
    np.testing.assert_allclose(rewards.numpy().ravel(), np.log(proximity.numpy()), rtol=1e-5)  # the default, log p
    assert rewards.shape == (3, 1) and float(rewards.max()) <= 0.0


@pytest.mark.parametrize("form", REWARD_FORMS)
def test_every_sampled_reward_is_p_phis_as_it_stood_before_its_step(form):
    buffer = empty_buffer(reward_form=form, **SMALL_DISTANCE)
    for episode in range(3):
        add_episode(buffer, episode, 10)
    before = {key: value.clone() for key, value in buffer.distance.state_dict().items()}
    samples = buffer.sample(64)  # 4 in 5 relabelled (n_sampled_goal 4), the rest with their own goal
    after = {key: value.clone() for key, value in buffer.distance.state_dict().items()}
    buffer.distance.load_state_dict(before)
    with th.no_grad():
        p = buffer.distance.proximity(samples.next_observations["achieved_goal"], samples.observations["desired_goal"])
    expected = {"proximity_minus_one": p - 1, "log_proximity": th.log(p), "threshold": -(p < 0.5).float()}[form]
    np.testing.assert_allclose(samples.rewards.numpy().ravel(), expected.numpy(), rtol=1e-5, atol=1e-6)
    assert (samples.rewards != 7.0).all()  # never the env's stored reward
    assert any(not th.equal(after[key], before[key]) for key in before)  # p_phi then took its gradient step


def unchanged(before: list[th.Tensor], distance: th.nn.Module) -> bool:
    return all(th.equal(a, b) for a, b in zip(before, distance.parameters(), strict=True))


def test_p_phi_trains_only_from_finished_episodes():
    buffer = empty_buffer(**SMALL_DISTANCE)
    add_episode(buffer, 0, 10)
    add_episode(buffer, 1, 8, finished=False)  # the episode under way
    before = [p.detach().clone() for p in buffer.distance.parameters()]
    buffer.train_distance(30)
    assert unchanged(before, buffer.distance)  # one finished episode: no D-2 pair yet, no step
    buffer = empty_buffer(**SMALL_DISTANCE)
    add_episode(buffer, 0, 10)
    add_episode(buffer, 2, 6)
    add_episode(buffer, 1, 8, finished=False)
    for _ in range(20):
        for goals in buffer.sample_distance_pairs(64, buffer.distance.threshold)[:4]:
            assert set(goals[:, 0].numpy()) <= {0.0, 2.0}
    before = [p.detach().clone() for p in buffer.distance.parameters()]
    buffer.train_distance(30)
    assert not unchanged(before, buffer.distance)


def test_the_pairs_follow_eq_6_to_8():
    buffer = empty_buffer(**SMALL_DISTANCE)  # threshold n = 2
    lengths = {0: 10, 1: 4, 2: 12}
    for episode, length in lengths.items():
        add_episode(buffer, episode, length)
    pairs = buffer.sample_distance_pairs(2000, buffer.distance.threshold)
    anchors, near, far, other = (g.numpy() for g in pairs[:4])
    has_far = pairs.has_far_partner.numpy()
    assert (near[:, 0] == anchors[:, 0]).all() and (np.abs(near[:, 1] - anchors[:, 1]) <= 2).all()  # D+: |i - j| <= n
    assert (far[has_far, 0] == anchors[has_far, 0]).all() and (np.abs(far[has_far, 1] - anchors[has_far, 1]) > 2).all()
    assert (other[:, 0] != anchors[:, 0]).all()  # D-2: another episode
    for goals in (anchors, near, far, other):  # states 0..T of their episode
        assert all(0 <= state <= lengths[int(episode)] for episode, state in goals)
    assert set(anchors[:, 1][anchors[:, 0] == 2]) == set(range(13))  # anchors reach every state, the last one too


def test_a_bad_reward_form_is_named():
    with pytest.raises(ValueError, match="reward_form must be one of proximity_minus_one, log_proximity, threshold"):
        empty_buffer(reward_form="p")


def test_several_envs_and_save_load_keep_p_phi(tmp_path):
    env = make_vec_env(POINT_MASS, n_envs=2, seed=0)
    model = make_her_dqn_learned_reward(env, batch_size=32, policy_kwargs=dict(net_arch=[32]), seed=0,
                                        replay_buffer_kwargs=SMALL_DISTANCE).learn(300)  # fmt: skip
    assert model.replay_buffer.distance_loss is not None
    model.save(tmp_path / "model")
    model.save_replay_buffer(tmp_path / "buffer")
    loaded = LearnedRewardDQN.load(tmp_path / "model", env=env)
    for key, value in model.replay_buffer.distance.state_dict().items():
        assert th.equal(value, loaded.replay_buffer.distance.state_dict()[key])
    loaded.load_replay_buffer(tmp_path / "buffer")
    pairs = (np.random.rand(5, 2).astype(np.float32), np.random.rand(5, 2).astype(np.float32))
    np.testing.assert_array_equal(
        model.replay_buffer.learned_rewards(*pairs, None), loaded.replay_buffer.learned_rewards(*pairs, None)
    )
    observations = env.reset()
    np.testing.assert_array_equal(
        model.predict(observations, deterministic=True)[0], loaded.predict(observations, deterministic=True)[0]
    )


@pytest.mark.parametrize("model_class", [LearnedRewardSAC, LearnedRewardTQC])
def test_sac_and_tqc_learn_from_p_phis_reward(model_class, tmp_path):
    env = make_vec_env("sb3_gcslnf/CarPointMass-v0", n_envs=2, seed=0)
    model = model_class("MultiInputPolicy", env, replay_buffer_class=LearnedRewardHerReplayBuffer,
                        replay_buffer_kwargs=SMALL_DISTANCE, learning_starts=100, batch_size=32, buffer_size=2000,
                        policy_kwargs=dict(net_arch=[32]), seed=0).learn(160)  # fmt: skip
    assert model.replay_buffer.distance_loss is not None
    model.save(tmp_path / "model")
    loaded = model_class.load(tmp_path / "model", env=env)
    for key, value in model.replay_buffer.distance.state_dict().items():
        assert th.equal(value, loaded.replay_buffer.distance.state_dict()[key])


def test_the_zoo_selects_it_for_her_dqn_by_a_hyperparameter(tmp_path):
    command = [sys.executable, "-m", "sb3_gcslnf.zoo", "train", "--algo", "her_dqn", "--env", POINT_MASS, "-n", "200",
               "-f", str(tmp_path), "--eval-freq", "-1", "--seed", "0", "-params",
               "replay_buffer_class:'LearnedRewardHerReplayBuffer'", "learning_starts:100"]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    saved = next(tmp_path.rglob("sb3_gcslnf-PointMass-v0.zip"))
    loaded = LearnedRewardDQN.load(saved, env=make_vec_env(POINT_MASS))
    assert isinstance(loaded.replay_buffer, LearnedRewardHerReplayBuffer)
    assert "replay_buffer.distance" in loaded.get_parameters()
