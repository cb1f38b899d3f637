# SB3's DQN + HerReplayBuffer with rl-zoo3's tuned DQN settings (an extra column, not the paper's): rl-zoo3 has no
# DQN entry for goal envs, so these are its tuned LunarLander-v3 entry (dqn.yml), learning_starts raised to two
# episodes (HER samples finished episodes only). Rewarded by the env's -||s - g||. What is not written here is
# SB3's default. n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo her_dqn_tuned --env sb3_gcslnf/PointMass-v0

sb3_gcslnf/PointMass-v0: &defaults
  n_timesteps: 30000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.00063
  batch_size: 128
  buffer_size: 50000
  target_update_interval: 250
  gradient_steps: -1
  exploration_fraction: 0.12
  exploration_final_eps: 0.1
  policy_kwargs: "dict(net_arch=[256, 256])"
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"
  # learning_starts: SB3's 100, two episodes of T = 50

sb3_gcslnf/PointMassObstacle-v0: &t70
  <<: *defaults
  learning_starts: 140  # two episodes

sb3_gcslnf/FourRoom-v0: *t70

sb3_gcslnf/LidarNav-v0: &long
  <<: *defaults
  n_timesteps: 50000

sb3_gcslnf/Pusher-v0: *long
