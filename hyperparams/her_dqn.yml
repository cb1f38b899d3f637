# The paper's HER DQN (appendix A) for rl-zoo3:
#   python -m rl_zoo3.train --algo dqn --env sb3_gcslnf/PointMass-v0 --gym-packages sb3_gcslnf -conf hyperparams/her_dqn.yml
# The same settings as sb3_gcslnf.her.her_dqn_kwargs (tests/test_hyperparams.py checks they agree).

sb3_gcslnf/PointMass-v0:
  n_timesteps: 30000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 50
  exploration_initial_eps: 0.001
  exploration_final_eps: 0.001
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/PointMassObstacle-v0:
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 140
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 70
  exploration_initial_eps: 0.001
  exploration_final_eps: 0.001
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/FourRoom-v0:
  n_timesteps: 100000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 140
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 70
  exploration_initial_eps: 0.001
  exploration_final_eps: 0.001
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/LidarNav-v0:
  n_timesteps: 100000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 50
  exploration_initial_eps: 0.001
  exploration_final_eps: 0.001
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/Pusher-v0:
  n_timesteps: 100000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 50
  exploration_initial_eps: 0.001
  exploration_final_eps: 0.001
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"
