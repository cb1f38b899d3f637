# The paper's HER DDPG (appendix A) for rl-zoo3:
#   python -m rl_zoo3.train --algo ddpg --env sb3_gcslnf/CarPointMass-v0 --gym-packages sb3_gcslnf -conf hyperparams/her_ddpg.yml
# The same settings as sb3_gcslnf.her.her_ddpg_kwargs (tests/test_hyperparams.py checks they agree).

sb3_gcslnf/CarPointMass-v0:
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/CarFourRoom-v0:
  n_timesteps: 100000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 200
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/FetchReach-v0:
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: dense
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"

sb3_gcslnf/FetchPush-v0:
  n_timesteps: 200000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: dense
  learning_rate: 0.001
  batch_size: 256
  gamma: 0.99
  learning_starts: 100
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: "dict(n_sampled_goal=4, goal_selection_strategy='future')"
  policy_kwargs: "dict(net_arch=[400, 300], activation_fn=nn.SiLU)"
