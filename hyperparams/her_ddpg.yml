# HER DDPG of the paper (appendix A): SB3's DDPG + HerReplayBuffer (SB3's relabelling: 4 future goals per
# transition), rewarded by the env's -||s - g|| (reward_type: l2). What is not written here is SB3's default.
# n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo her_ddpg --env sb3_gcslnf/CarPointMass-v0

sb3_gcslnf/CarPointMass-v0: &defaults
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2  # the paper's reward, -||s - g||
  replay_buffer_class: HerReplayBuffer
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
