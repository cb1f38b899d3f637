# HER DQN of the paper (appendix A): SB3's DQN + HerReplayBuffer (SB3's relabelling: 4 future goals per
# transition), rewarded by the env's -||s - g|| (reward_type: l2). What is not written here is SB3's default.
# n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo her_dqn --env sb3_gcslnf/PointMass-v0

sb3_gcslnf/PointMass-v0: &defaults
  n_timesteps: 30000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2  # the paper's reward, -||s - g||
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  batch_size: 256
  train_freq: 1
  target_update_interval: 50  # T: the target net is copied after every trajectory
  exploration_initial_eps: 0.001  # the paper's epsilon
  exploration_final_eps: 0.001
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"  # GCSL-NF's network (appendix B)
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"
  # learning_starts: SB3's 100, two episodes of T = 50 (HER samples finished episodes only)

sb3_gcslnf/PointMassObstacle-v0: &t70
  <<: *defaults
  learning_starts: 140  # two episodes
  target_update_interval: 70

sb3_gcslnf/FourRoom-v0: *t70

sb3_gcslnf/LidarNav-v0: &long
  <<: *defaults
  n_timesteps: 50000

sb3_gcslnf/Pusher-v0: *long
