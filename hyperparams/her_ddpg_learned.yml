# HER DDPG of the paper rewarded by the learned distance p_phi instead of the env's reward (an extra column):
# LearnedRewardHerReplayBuffer (SB3's relabelling, p_phi trained online, reward log p). The env needs no reward
# function. What is not written here is SB3's default, or the buffer's. n_timesteps: the paper's row budget.
#   python -m sb3_gcslnf.zoo train --algo her_ddpg_learned --env sb3_gcslnf/CarPointMass-v0

sb3_gcslnf/CarPointMass-v0: &defaults
  n_timesteps: 50000
  policy: MultiInputPolicy
  replay_buffer_class: LearnedRewardHerReplayBuffer
  learning_starts: 1000  # 20 episodes of uniform random actions first (the paper names none)
  noise_type: normal  # Gaussian exploration noise, DDPG's source of exploration
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[256, 256, 256])"  # the original HER's actor and critic (SB3's ReLU)
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"

sb3_gcslnf/CarFourRoom-v0:
  <<: *defaults
  learning_starts: 2000  # 20 episodes of T = 100

sb3_gcslnf/FetchReach-v0: *defaults

sb3_gcslnf/FetchPush-v0: *defaults
